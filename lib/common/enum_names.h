#pragma once
// The names of an enum's values in files, declared once per enum: the reader,
// the writer, the error message ("is not one of ...") and the format docs all
// come from the same list.

#include <string>
#include <utility>
#include <vector>

#include "common/input_error.h"

namespace ehtm {

template <class E>
class EnumNames {
 public:
  EnumNames(std::initializer_list<std::pair<const char*, E>> items) : items_(items) {}

  const char* name(E value) const {
    for (const auto& [n, v] : items_) {
      if (v == value) return n;
    }
    return "unknown";
  }
  /// InputError "<context>: field '<field>' = "<text>" is not one of a, b, c".
  E parse(const std::string& text, const std::string& context,
          const std::string& field) const {
    for (const auto& [n, v] : items_) {
      if (text == n) return v;
    }
    throw InputError(context + ": field '" + field + "' = \"" + text +
                     "\" is not one of " + list());
  }
  /// Whether `text` is one of the names.
  bool contains(const std::string& text) const {
    for (const auto& [n, v] : items_) {
      if (text == n) return true;
    }
    return false;
  }
  /// "a, b, c"
  std::string list(const char* separator = ", ") const {
    std::string out;
    for (const auto& [n, v] : items_)
      out += (out.empty() ? "" : separator) + std::string(n);
    return out;
  }
  const std::vector<std::pair<const char*, E>>& items() const { return items_; }

 private:
  std::vector<std::pair<const char*, E>> items_;
};

}  // namespace ehtm

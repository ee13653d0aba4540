#pragma once
// One declarative table per input format: each field once, with its name,
// type, unit, default, allowed range and a one-line description. Reading (a
// JSON file or a dict from Python), the unknown-field check, validation of a
// struct built in code, the error messages and the format's documentation
// (Markdown, printed by `ehtm formats`) all come from that table, so they
// cannot disagree. Defaults are the struct's own default member initialisers:
// the table shows them, it does not repeat them.
//
// A field's value in a file may be in another unit than the struct's (deg in
// a file, rad inside): `scale` converts at the boundary (stored = file value
// * scale), and the table shows the file's unit.

#include <array>
#include <cmath>
#include <functional>
#include <limits>
#include <map>
#include <nlohmann/json.hpp>
#include <string>
#include <type_traits>
#include <vector>

#include "common/enum_names.h"
#include "common/input_error.h"
#include "common/output_file.h"
#include "common/piecewise_linear.h"
#include "common/unit_vector.h"

namespace ehtm {

constexpr double kInf = std::numeric_limits<double>::infinity();

/// An interval of allowed values; NaN is never inside.
struct Range {
  double lower{-kInf};
  bool lower_open{true};  ///< true: the lower bound itself is excluded
  double upper{kInf};
  bool upper_open{true};

  bool contains(double value) const {
    if (!(value == value)) return false;
    const bool above = lower_open ? value > lower : value >= lower;
    const bool below = upper_open ? value < upper : value <= upper;
    return above && below;
  }
  /// e.g. "(0, inf)" or "[0, 1]".
  std::string text() const;

  static Range any() { return {}; }
  static Range positive() { return {0, true, kInf, true}; }      ///< (0, inf)
  static Range nonNegative() { return {0, false, kInf, true}; }  ///< [0, inf)
  static Range unitClosed() { return {0, false, 1, false}; }     ///< [0, 1]
  static Range from(double lower, double upper, bool lower_open = false,
                    bool upper_open = false) {
    return {lower, lower_open, upper, upper_open};
  }
};

/// The JSON value as a finite number; InputError naming the field otherwise.
double jsonNumber(const nlohmann::json& v, const std::string& context,
                  const std::string& field);
/// A schedule: a number (constant), a "t:v,..." string, or an array of
/// [t, v] pairs.
PiecewiseLinear jsonSchedule(const nlohmann::json& v, const std::string& context,
                             const std::string& field);
/// "<context>: field '<field>' must be <what>, got <json>".
InputError wrongType(const std::string& context, const std::string& field,
                     const std::string& what, const nlohmann::json& got);
/// Parses a JSON file (common/input_file.h: a regular file of bounded size,
/// bounded nesting, no key twice); InputError names the file (and, where the
/// parser got that far, the last field it read).
nlohmann::json readJsonFile(const std::string& path);
/// Inline JSON (text starting with '{') or a JSON file's path, as a
/// command-line value; InputError naming `option` or the file.
nlohmann::json jsonFileOrInline(const std::string& text, const std::string& option);
/// A whole decimal number from text (a command-line value); InputError naming
/// `context` for anything else ("12abc", "", "nan", "1e999").
double parseFiniteNumber(const std::string& text, const std::string& context);

template <class T>
class FieldTable {
 public:
  struct Field {
    std::string name, type, unit, default_text, allowed, doc;
    bool required{false};
    /// Reads the field's JSON value into the struct (context: "file: path").
    std::function<void(const nlohmann::json&, T&, const std::string&)> read;
    /// Checks the field of a struct built in code (empty: nothing to check).
    std::function<void(const T&, const std::string&)> check;
    /// Writes the field's value (empty: not written).
    std::function<void(const T&, nlohmann::json&)> write;
  };

  /// A field's documentation, for a custom field (its reader is the caller's);
  /// a default of "required" makes it required.
  static Field describe(std::string name, std::string type, std::string unit,
                        std::string allowed, std::string default_text, std::string doc) {
    Field f;
    f.name = std::move(name);
    f.type = std::move(type);
    f.unit = std::move(unit);
    f.allowed = std::move(allowed);
    f.required = default_text == "required";
    f.default_text = std::move(default_text);
    f.doc = std::move(doc);
    return f;
  }

  explicit FieldTable(std::string title, std::string intro = "")
      : title_(std::move(title)), intro_(std::move(intro)) {}

  // Numbers ------------------------------------------------------------------
  /// A number; `member` is a member pointer or a callable that returns a
  /// reference to the field (for nested members).
  template <class Member>
  FieldTable& number(const char* name, Member member, const char* unit, Range range,
                     const char* doc, double scale = 1.0) {
    const auto get = access(member);
    Field f = base(name, "number", unit, range.text(), doc);
    f.default_text = formatNumber(get(prototype_) / scale);
    const std::string field = name;
    f.read = [=](const nlohmann::json& v, T& t, const std::string& ctx) {
      const double x = jsonNumber(v, ctx, field);
      if (!range.contains(x))
        throw outOfRange(ctx, field, x, range.text() + unitText(unit));
      get(t) = x * scale;
    };
    f.check = [=](const T& t, const std::string& ctx) {
      const double x = get(mut(t)) / scale;
      if (!range.contains(x))
        throw outOfRange(ctx, field, x, range.text() + unitText(unit));
    };
    f.write = [=](const T& t, nlohmann::json& j) { j[field] = get(mut(t)) / scale; };
    return add(std::move(f));
  }
  /// A whole number (int or unsigned member).
  template <class Member>
  FieldTable& integer(const char* name, Member member, Range range, const char* doc) {
    const auto get = access(member);
    using I = std::decay_t<decltype(get(prototype_))>;
    Field f = base(name, "integer", "-", range.text(), doc);
    f.default_text = std::to_string(get(prototype_));
    const std::string field = name;
    f.read = [=](const nlohmann::json& v, T& t, const std::string& ctx) {
      const double x = jsonNumber(v, ctx, field);
      if (x != std::floor(x)) throw wrongType(ctx, field, "a whole number", v);
      if (!range.contains(x)) throw outOfRange(ctx, field, x, range.text());
      get(mut(t)) = static_cast<I>(x);
    };
    f.check = [=](const T& t, const std::string& ctx) {
      const double x = static_cast<double>(get(mut(t)));
      if (!range.contains(x)) throw outOfRange(ctx, field, x, range.text());
    };
    f.write = [=](const T& t, nlohmann::json& j) { j[field] = get(mut(t)); };
    return add(std::move(f));
  }

  // Other scalars -------------------------------------------------------------
  template <class Member>
  FieldTable& boolean(const char* name, Member member, const char* doc) {
    const auto get = access(member);
    Field f = base(name, "boolean", "-", "true, false", doc);
    f.default_text = get(prototype_) ? "true" : "false";
    const std::string field = name;
    f.read = [=](const nlohmann::json& v, T& t, const std::string& ctx) {
      if (!v.is_boolean()) throw wrongType(ctx, field, "true or false", v);
      get(mut(t)) = v.get<bool>();
    };
    f.write = [=](const T& t, nlohmann::json& j) { j[field] = get(mut(t)); };
    return add(std::move(f));
  }
  template <class Member>
  FieldTable& string(const char* name, Member member, const char* doc) {
    const auto get = access(member);
    Field f = base(name, "string", "-", "any", doc);
    f.default_text = get(prototype_).empty() ? "-" : "\"" + get(prototype_) + "\"";
    const std::string field = name;
    f.read = [=](const nlohmann::json& v, T& t, const std::string& ctx) {
      if (!v.is_string()) throw wrongType(ctx, field, "a string", v);
      get(mut(t)) = v.get<std::string>();
    };
    f.write = [=](const T& t, nlohmann::json& j) { j[field] = get(mut(t)); };
    return add(std::move(f));
  }
  /// A string that becomes part of file names (common/output_file.h's
  /// isFileNamePart: letters, digits, '_' and '-', 1 to 64 of them), so that
  /// no input can name a file outside the output folder.
  template <class Member>
  FieldTable& fileName(const char* name, Member member, const char* doc) {
    string(name, member, doc);
    Field& f = fields_.back();
    f.allowed = kFileNamePartRule;
    const auto read = f.read;
    const std::string field = name;
    const auto get = access(member);
    f.read = [=](const nlohmann::json& v, T& t, const std::string& ctx) {
      read(v, t, ctx);
      if (!isFileNamePart(get(mut(t))))
        throw InputError(ctx + ": field '" + field + "' = \"" + get(mut(t)) +
                         "\" must be " + kFileNamePartRule + " (it names files)");
    };
    return *this;
  }
  template <class Member, class E>
  FieldTable& choice(const char* name, Member member, const EnumNames<E>& names,
                     const char* doc) {
    const auto get = access(member);
    Field f = base(name, "string", "-", names.list(), doc);
    f.default_text = std::string("\"") + names.name(get(prototype_)) + "\"";
    const std::string field = name;
    f.read = [=](const nlohmann::json& v, T& t, const std::string& ctx) {
      if (!v.is_string()) throw wrongType(ctx, field, "one of " + names.list(), v);
      get(mut(t)) = names.parse(v.get<std::string>(), ctx, field);
    };
    f.write = [=](const T& t, nlohmann::json& j) { j[field] = names.name(get(mut(t))); };
    return add(std::move(f));
  }
  /// Free text or any JSON, kept for people (description, provenance).
  FieldTable& note(const char* name, const char* type, const char* doc) {
    Field f = base(name, type, "-", "any", doc);
    f.default_text = "-";
    f.read = [](const nlohmann::json&, T&, const std::string&) {};
    return add(std::move(f));
  }

  // Compound values -------------------------------------------------------------
  /// A number (constant) or a "t:v,..." string [s:unit]; every value in `range`.
  template <class Member>
  FieldTable& schedule(const char* name, Member member, const char* unit, Range range,
                       const char* doc) {
    const auto get = access(member);
    Field f = base(name, "schedule", unit, range.text(), doc);
    f.default_text = scheduleText(get(prototype_));
    const std::string field = name;
    const auto check = [=](const PiecewiseLinear& c, const std::string& ctx) {
      for (double x : {c.minValue(), c.maxValue()}) {
        if (!range.contains(x))
          throw outOfRange(ctx, field, x, range.text() + unitText(unit));
      }
    };
    f.read = [=](const nlohmann::json& v, T& t, const std::string& ctx) {
      PiecewiseLinear c = jsonSchedule(v, ctx, field);
      check(c, ctx);
      get(mut(t)) = std::move(c);
    };
    f.check = [=](const T& t, const std::string& ctx) { check(get(mut(t)), ctx); };
    f.write = [=](const T& t, nlohmann::json& j) {
      const PiecewiseLinear& c = get(mut(t));
      if (c.points().size() == 1) {
        j[field] = c.points()[0].value;
      } else {
        const std::string text = scheduleText(c);
        j[field] = text.substr(1, text.size() - 2);
      }
    };
    return add(std::move(f));
  }
  template <class Member>
  FieldTable& numbers(const char* name, Member member, const char* unit, Range each,
                      const char* doc) {
    const auto get = access(member);
    Field f =
        base(name, "array of numbers", unit, each.text() + " each, at least one", doc);
    f.default_text = listText(get(prototype_));
    const std::string field = name;
    f.read = [=](const nlohmann::json& v, T& t, const std::string& ctx) {
      if (!v.is_array() || v.empty())
        throw wrongType(ctx, field, "a non-empty array of numbers", v);
      std::vector<double> out;
      for (const auto& x : v) {
        const double d = jsonNumber(x, ctx, field);
        if (!each.contains(d))
          throw outOfRange(ctx, field, d, each.text() + unitText(unit));
        out.push_back(d);
      }
      get(mut(t)) = std::move(out);
    };
    // A struct built in code: each value in range (how many there must be is
    // the owner's rule: a command may leave the array empty).
    f.check = [=](const T& t, const std::string& ctx) {
      for (double d : get(mut(t))) {
        if (!each.contains(d))
          throw outOfRange(ctx, field, d, each.text() + unitText(unit));
      }
    };
    f.write = [=](const T& t, nlohmann::json& j) { j[field] = get(mut(t)); };
    return add(std::move(f));
  }
  /// An object of numbers by name ({"BRAC": 0.2, ...}); every value in `range`.
  template <class Member>
  FieldTable& numberMap(const char* name, Member member, const char* unit, Range range,
                        const char* doc) {
    const auto get = access(member);
    Field f = base(name, "object of numbers", unit, range.text() + " each", doc);
    f.default_text = "{}";
    const std::string field = name;
    f.read = [=](const nlohmann::json& v, T& t, const std::string& ctx) {
      if (!v.is_object()) throw wrongType(ctx, field, "an object of numbers", v);
      std::map<std::string, double> out;
      for (const auto& [key, x] : v.items()) {
        const double d = jsonNumber(x, ctx + ": " + field, key);
        if (!range.contains(d))
          throw outOfRange(ctx + ": " + field, key, d, range.text() + unitText(unit));
        out[key] = d;
      }
      get(t) = std::move(out);
    };
    f.write = [=](const T& t, nlohmann::json& j) { j[field] = get(mut(t)); };
    return add(std::move(f));
  }
  /// [x, y, z]; with `unit_vector`, normalised to length 1 (zero is an error).
  template <class Member>
  /// Three numbers; each at most `max_abs` in magnitude (physical bounds: a
  /// value beyond them is refused, not carried into the dynamics).
  FieldTable& vec3(const char* name, Member member, const char* unit, const char* doc,
                   bool unit_vector = false, double max_abs = kInf) {
    const auto get = access(member);
    const Range each = Range::from(-max_abs, max_abs);
    Field f = base(name, "[x, y, z]", unit,
                   unit_vector ? "not zero (normalised)"
                               : (std::isinf(max_abs) ? "any" : "each in " + each.text()),
                   doc);
    f.default_text =
        listText({get(prototype_)[0], get(prototype_)[1], get(prototype_)[2]});
    const std::string field = name;
    f.read = [=](const nlohmann::json& v, T& t, const std::string& ctx) {
      if (!v.is_array() || v.size() != 3)
        throw wrongType(ctx, field, "an array of 3 numbers", v);
      std::array<double, 3> out{};
      for (int i = 0; i < 3; ++i) {
        out[i] = jsonNumber(v[i], ctx, field);
        if (!unit_vector && !each.contains(out[i]))
          throw outOfRange(ctx, field + "[" + std::to_string(i) + "]", out[i], each.text());
      }
      if (unit_vector && !normaliseDirection(out))
        throw InputError(ctx + ": field '" + field + "' must not be zero");
      get(mut(t)) = out;
    };
    f.write = [=](const T& t, nlohmann::json& j) { j[field] = get(mut(t)); };
    return add(std::move(f));
  }
  template <class Member, class S>
  FieldTable& object(const char* name, Member member, const FieldTable<S>& sub,
                     const char* doc) {
    const auto get = access(member);
    Field f = base(name, "object", "-", "see " + sub.title(), doc);
    f.default_text = "see " + sub.title();
    f.read = [get, &sub, field = std::string(name)](const nlohmann::json& v, T& t,
                                                    const std::string& ctx) {
      sub.read(v, get(mut(t)), ctx + ": " + field);
    };
    f.check = [get, &sub, field = std::string(name)](const T& t, const std::string& ctx) {
      sub.validate(get(mut(t)), ctx + ": " + field);
    };
    f.write = [get, &sub, field = std::string(name)](const T& t, nlohmann::json& j) {
      j[field] = sub.write(get(mut(t)));
    };
    return add(std::move(f));
  }
  template <class Member, class S>
  FieldTable& objects(const char* name, Member member, const FieldTable<S>& sub,
                      const char* doc, std::size_t min_size = 0) {
    const auto get = access(member);
    Field f = base(
        name, "array of objects", "-",
        "see " + sub.title() + (min_size ? ", at least " + std::to_string(min_size) : ""),
        doc);
    f.default_text = min_size ? "-" : "[]";
    f.read = [get, &sub, min_size, field = std::string(name)](
                 const nlohmann::json& v, T& t, const std::string& ctx) {
      if (!v.is_array() || v.size() < min_size) {
        throw wrongType(ctx, field,
                        "an array of at least " + std::to_string(min_size) + " objects",
                        v);
      }
      std::vector<S> out;
      for (std::size_t i = 0; i < v.size(); ++i) {
        out.push_back(sub.read(v[i], ctx + ": " + field + "[" + std::to_string(i) + "]"));
      }
      get(mut(t)) = std::move(out);
    };
    f.check = [get, &sub, field = std::string(name)](const T& t, const std::string& ctx) {
      for (std::size_t i = 0; i < get(mut(t)).size(); ++i)
        sub.validate(get(mut(t))[i], ctx + ": " + field + "[" + std::to_string(i) + "]");
    };
    f.write = [get, &sub, field = std::string(name)](const T& t, nlohmann::json& j) {
      j[field] = nlohmann::json::array();
      for (const S& s : get(mut(t))) j[field].push_back(sub.write(s));
    };
    return add(std::move(f));
  }
  /// Anything else: the caller writes the reader (and the check, if any).
  FieldTable& custom(Field f) { return add(std::move(f)); }

  // Modifiers of the field added last ----------------------------------------
  FieldTable& required() {
    fields_.back().required = true;
    fields_.back().default_text = "required";
    return *this;
  }
  FieldTable& defaultText(std::string text) {
    fields_.back().default_text = std::move(text);
    return *this;
  }

  // Use -------------------------------------------------------------------------
  /// Reads `j` over `out` (fields left out keep out's values). InputError for
  /// a non-object, an unknown field, a missing required field or a bad value.
  void read(const nlohmann::json& j, T& out, const std::string& context) const {
    if (!j.is_object()) {
      throw InputError(context + ": expected a JSON object, got " +
                       std::string(j.type_name()));
    }
    for (const auto& item : j.items()) {
      if (find(item.key()) == nullptr) {
        throw InputError(context + ": unknown field '" + item.key() +
                         "' (known: " + names() + ")");
      }
    }
    for (const Field& f : fields_) {
      if (j.contains(f.name)) {
        f.read(j.at(f.name), out, context);
      } else if (f.required) {
        throw InputError(context + ": required field '" + f.name + "' is missing");
      }
    }
  }
  T read(const nlohmann::json& j, const std::string& context) const {
    T out{};
    read(j, out, context);
    return out;
  }
  /// Reads one field's value (a command-line option given as JSON).
  void readField(const std::string& name, const nlohmann::json& v, T& out,
                 const std::string& context) const {
    const Field* f = find(name);
    if (f == nullptr) throw std::logic_error(title_ + " has no field " + name);
    f->read(v, out, context);
  }
  /// Every field that has a writer; reads back to the same struct.
  nlohmann::json write(const T& t) const {
    nlohmann::json j = nlohmann::json::object();
    for (const Field& f : fields_) {
      if (f.write) f.write(t, j);
    }
    return j;
  }
  /// Range checks of a struct built in code (the same messages as reading).
  void validate(const T& t, const std::string& context) const {
    for (const Field& f : fields_) {
      if (f.check) f.check(t, context);
    }
  }

  const Field* find(const std::string& name) const {
    for (const Field& f : fields_) {
      if (f.name == name) return &f;
    }
    return nullptr;
  }
  const Field& field(const std::string& name) const {
    const Field* f = find(name);
    if (f == nullptr) throw std::logic_error(title_ + " has no field " + name);
    return *f;
  }
  const std::vector<Field>& fields() const { return fields_; }
  const std::string& title() const { return title_; }
  const T& prototype() const { return prototype_; }
  std::string names() const {
    std::string out;
    for (const Field& f : fields_) out += (out.empty() ? "" : ", ") + f.name;
    return out;
  }
  /// "### title", the intro, and one table row per field.
  std::string markdown() const {
    std::string md = "## " + title_ + "\n\n";
    if (!intro_.empty()) md += intro_ + "\n\n";
    md +=
        "| field | type | unit | default | allowed | description |\n"
        "|---|---|---|---|---|---|\n";
    for (const Field& f : fields_) {
      md += "| `" + f.name + "` | " + f.type + " | " + f.unit + " | " + f.default_text +
            " | " + f.allowed + " | " + f.doc + " |\n";
    }
    return md;
  }

 private:
  template <class M>
  static auto access(M T::*m) {
    return [m](T& t) -> M& { return t.*m; };
  }
  template <class Get, class = std::enable_if_t<!std::is_member_pointer_v<Get>>>
  static Get access(Get get) {
    return get;
  }
  /// Fields are read through one accessor; checks and writers only read.
  static T& mut(const T& t) { return const_cast<T&>(t); }
  static std::string unitText(const char* unit) {
    const std::string u = unit;
    return u.empty() || u == "-" ? "" : " " + u;
  }
  static std::string listText(const std::vector<double>& v) {
    std::string out = "[";
    for (std::size_t i = 0; i < v.size(); ++i)
      out += (i ? ", " : "") + formatNumber(v[i]);
    return out + "]";
  }
  static std::string scheduleText(const PiecewiseLinear& c) {
    if (c.points().size() == 1) return formatNumber(c.points()[0].value);
    std::string out = "\"";
    for (std::size_t i = 0; i < c.points().size(); ++i) {
      out += (i ? "," : "") + formatNumber(c.points()[i].t) + ":" +
             formatNumber(c.points()[i].value);
    }
    return out + "\"";
  }
  Field base(const char* name, std::string type, const char* unit, std::string allowed,
             const char* doc) const {
    Field f;
    f.name = name;
    f.type = std::move(type);
    f.unit = unit;
    f.allowed = std::move(allowed);
    f.doc = doc;
    return f;
  }
  FieldTable& add(Field f) {
    if (find(f.name) != nullptr)
      throw std::logic_error(title_ + ": field twice: " + f.name);
    fields_.push_back(std::move(f));
    return *this;
  }

  std::string title_, intro_;
  T prototype_{};
  std::vector<Field> fields_;
};

}  // namespace ehtm

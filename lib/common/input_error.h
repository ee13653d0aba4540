#pragma once
// Errors in user input (files, command-line values). Each message names where
// the bad value came from (file and field), the value, and what is allowed.

#include <sstream>
#include <stdexcept>
#include <string>

namespace ehtm {

class InputError : public std::runtime_error {
 public:
  explicit InputError(const std::string& message) : std::runtime_error(message) {}
};

/// Formats a number so that an error message shows it without losing digits.
inline std::string formatNumber(double value) {
  std::ostringstream out;
  out.precision(10);
  out << value;
  return out.str();
}

/// "<context>: field '<field>' = <value> is outside <allowed>".
inline InputError outOfRange(const std::string& context, const std::string& field,
                             double value, const std::string& allowed) {
  return InputError(context + ": field '" + field + "' = " + formatNumber(value) +
                    " is outside the allowed range " + allowed);
}

}  // namespace ehtm

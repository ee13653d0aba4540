#pragma once
// A number as a table cell: printf-formatted, empty for NaN (no value), the
// one formatter of the studies' Markdown and CSV tables.

#include <cmath>
#include <cstdio>
#include <string>

namespace ehtm {

inline std::string formatCell(double value, const char* printf_format) {
  if (std::isnan(value)) return "";
  char buf[64];
  std::snprintf(buf, sizeof buf, printf_format, value);
  return buf;
}

}  // namespace ehtm

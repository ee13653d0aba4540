#pragma once
// Unit conversions at the file boundary. SI inside: angles in radians; files
// and tables say deg where a field's name ends in _deg.

#include <cmath>

namespace ehtm {

constexpr double kRadPerDeg = M_PI / 180.0;  ///< multiply degrees by this
constexpr double kDegPerRad = 180.0 / M_PI;  ///< multiply radians by this

}  // namespace ehtm

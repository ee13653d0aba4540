#pragma once
// A direction given as any non-zero finite vector, made a unit vector. Where
// the squares would overflow (components near 1e300) or underflow (near
// 1e-200), the largest component is divided out first.

#include <algorithm>
#include <array>
#include <cmath>

namespace ehtm {

/// Normalises `v` in place; false (v unchanged) if it is zero or not finite.
inline bool normaliseDirection(std::array<double, 3>& v) {
  if (!std::isfinite(v[0]) || !std::isfinite(v[1]) || !std::isfinite(v[2])) return false;
  std::array<double, 3> u = v;
  double n = std::sqrt(u[0] * u[0] + u[1] * u[1] + u[2] * u[2]);
  if (!(n > 1e-150) || !std::isfinite(n)) {
    const double m = std::max({std::fabs(u[0]), std::fabs(u[1]), std::fabs(u[2])});
    if (!(m > 0)) return false;
    for (double& c : u) c /= m;
    n = std::sqrt(u[0] * u[0] + u[1] * u[1] + u[2] * u[2]);
  }
  for (double& c : u) c /= n;
  v = u;
  return true;
}

}  // namespace ehtm

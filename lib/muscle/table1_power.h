#pragma once
// x^e for the muscle's power laws (the force-length relation, the PEE and
// the SEE). Table 1's exponents (1.5, 2.5, 3, and the SEE's 2.5 = dU_SEEnll /
// dU_SEEl) are square roots and products, within 2 ulp of std::pow and a
// fifth of its cost; any other exponent (a study varies them) is std::pow's.
// x >= 0 (a negative x gives NaN for 1.5 and 2.5 as std::pow does).

#include <cmath>

namespace ehtm {

inline double tablePower(double x, double e) {
  if (e == 1.5) return x * std::sqrt(x);
  if (e == 2.5) return x * x * std::sqrt(x);
  if (e == 3.0) return x * x * x;
  return std::pow(x, e);
}

}  // namespace ehtm

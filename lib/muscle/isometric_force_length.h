#pragma once
// CE isometric force-length relation (paper Eq. A4):
//   F_isom(l_CE) = exp(-| (l_CE/l_CEopt - 1) / dW |^nu),
// with (dW, nu) = (dW_des, nu_CEdes) for l_CE >= l_CEopt, (dW_asc, nu_CEasc) below.
// Dimensionless, 1 at l_CEopt.

#include <cmath>

#include "muscle/muscle_parameters.h"
#include "muscle/table1_power.h"

namespace ehtm {

inline double isometricForceLength(const MuscleParameters& p, double l_CE) {
  const double strain = l_CE / p.l_CEopt - 1.0;
  const bool descending = l_CE >= p.l_CEopt;
  const double width = descending ? p.dW_des : p.dW_asc;
  const double exponent = descending ? p.nu_CEdes : p.nu_CEasc;
  return std::exp(-tablePower(std::fabs(strain / width), exponent));
}

}  // namespace ehtm

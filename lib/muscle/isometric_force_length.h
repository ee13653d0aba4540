#pragma once
// CE isometric force-length relation (paper Eq. A4):
//   F_isom(l_CE) = exp(-| (l_CE/l_CEopt - 1) / dW |^nu),
// with (dW, nu) = (dW_des, nu_CEdes) for l_CE >= l_CEopt, (dW_asc, nu_CEasc) below.
// Dimensionless, 1 at l_CEopt. Its slope, for the stiffness at rest:
//   dF_isom/dl_CE = -F_isom nu |u|^(nu - 1) sign(u) / (dW l_CEopt),
//   u = (l_CE/l_CEopt - 1) / dW  (0 at l_CEopt, where nu > 1 makes it smooth).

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

/// dF_isom/dl_CE [1/m].
inline double isometricForceLengthSlope(const MuscleParameters& p, double l_CE) {
  const double strain = l_CE / p.l_CEopt - 1.0;
  if (strain == 0.0) return 0.0;
  const bool descending = l_CE >= p.l_CEopt;
  const double width = descending ? p.dW_des : p.dW_asc;
  const double exponent = descending ? p.nu_CEdes : p.nu_CEasc;
  const double u = std::fabs(strain / width);
  const double u_nu = tablePower(u, exponent);
  return -std::exp(-u_nu) * exponent * (u_nu / u) * (strain > 0.0 ? 1.0 : -1.0) /
         (width * p.l_CEopt);
}

}  // namespace ehtm

#pragma once
// Contractile element (paper Eq. A3): the Hill hyperbola
//   F_CE = F_max ((q F_isom + A_rel) / (1 - v_CE / (l_CEopt B_rel)) - A_rel),
// with activity- and length-dependent Hill constants (Haeufle et al. 2014):
//   concentric: A_rel = A_rel0 L_Arel (1 + 3q)/4, L_Arel = 1 below l_CEopt else F_isom;
//               B_rel = B_rel0 (3 + 4q)/7;
//   eccentric:  B_rel = B_rel,con q F_isom (1 - F_ecc) / (S_ecc (q F_isom + A_rel,con)),
//               A_rel = -F_ecc q F_isom.

#include "muscle/muscle_parameters.h"

namespace ehtm {

struct HillConstants {
  double A_rel;  ///< [-]
  double B_rel;  ///< [1/s]
};

inline HillConstants concentricHillConstants(const MuscleParameters& p, double l_CE,
                                             double F_isom, double q) {
  const double L_Arel = l_CE < p.l_CEopt ? 1.0 : F_isom;
  return {p.A_rel0 * L_Arel * (1.0 + 3.0 * q) / 4.0, p.B_rel0 * (3.0 + 4.0 * q) / 7.0};
}

inline HillConstants eccentricHillConstants(const MuscleParameters& p,
                                            const HillConstants& concentric,
                                            double F_isom, double q) {
  const double qF = q * F_isom;
  return {-p.F_ecc * qF,
          concentric.B_rel * qF * (1.0 - p.F_ecc) / (p.S_ecc * (qF + concentric.A_rel))};
}

inline double contractileForce(const MuscleParameters& p, const HillConstants& hill,
                               double F_isom, double q, double v_CE) {
  return p.F_max * ((q * F_isom + hill.A_rel) / (1.0 - v_CE / (p.l_CEopt * hill.B_rel)) -
                    hill.A_rel);
}

}  // namespace ehtm

#pragma once
// A three-element Hill muscle, the baseline of the paper's Fig. 4a (LS-DYNA's
// *MAT_MUSCLE layout): contractile element, parallel elastic element and a
// parallel damper side by side on a rigid tendon, no serial elastic or
// damping element. The fibre follows the MTU: l_CE = l_MTU - l_SEE0,
// v_CE = v_MTU. With the EHTM's force-length curve F_isom (Eq. A4) and PEE
// (Eqs. A5, A6), and the classic Hill force-velocity curve with constant
// (activity-independent) constants A_rel0, B_rel0:
//   concentric (v <= 0): F_CE = F_max ((q F_isom + A_rel0) / (1 - v/(l_CEopt B_rel0)) -
//   A_rel0),
//                        0 for shortening faster than v_max = l_CEopt B_rel0 q F_isom /
//                        A_rel0;
//   eccentric (v > 0):   the EHTM's eccentric hyperbola (asymptote F_ecc q F_isom F_max,
//                        slope S_ecc times the concentric one at v = 0);
//   F_MTU = F_CE + F_PEE + d_PE v,   d_PE = D_PE F_max A_rel0 / (l_CEopt B_rel0).
// Activity q is given (the activation dynamics' output, as the paper fed
// *MAT_MUSCLE a precomputed activation).

#include "muscle/muscle_model.h"

namespace ehtm {

/// Dimensionless parallel damping of the baseline, D_PE in d_PE above.
constexpr double kHill3ParallelDamping = 0.01;

struct Hill3Result {
  double F_isom, F_CE, F_PEE, F_damp, F_MTU;  ///< [-], [N] x 4
};

Hill3Result hill3Forces(const MuscleModel& muscle, double l_CE, double v_CE, double q);

}  // namespace ehtm

#pragma once
// Initial force equilibrium (paper section 2.2, umat41's start-up): with
// v_CE = 0 and v_MTU = 0 the SDE carries nothing, and l_CE is the root in
// (0, l_MTU) of
//   F_SEE(l_MTU - l_CE) - F_max q F_isom(l_CE) - F_PEE(l_CE) = 0,
// found by a bracketing solver (TOMS 748, Boost.Math), as umat41 uses Brent's
// ZEROIN on [0, l_MTU]; the bracket is narrowed first (solveFibreEquilibrium).
// The residual falls monotonically on the ascending limb; on the descending
// limb several roots can exist and the solver returns one of them.

#include <cmath>
#include <stdexcept>

#include "muscle/muscle_model.h"

namespace ehtm {

/// The MTU is so short that the tendon is slack at every fibre length: no
/// force equilibrium exists (a configuration, not a numerical failure).
class NoFibreEquilibrium : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

struct FibreEquilibrium {
  double l_CE;      ///< fibre length [m]
  double q;         ///< activity at that length [-]
  double residual;  ///< F_SEE - F_CE - F_PEE at the root [N]
};

/// The balance residual F_SEE(l_MTU - l_CE) - F_max q F_isom(l_CE) - F_PEE(l_CE) [N].
double isometricBalanceResidual(const MuscleModel& muscle, double l_CE, double l_MTU,
                                double q);

/// Solves for l_CE at a given activation state (q0 / gamma; ignored for the
/// constant model). Throws NoFibreEquilibrium when the MTU is so short that
/// no root exists (the tendon is slack at every fibre length). The solver
/// starts from the narrowest bracket it can prove: within 1e-4 l_CEopt of
/// `hint` (a nearby problem's root, e.g. a search's last point) where the
/// residual changes sign there, else [l_MTU - l_SEE(F_max + F_PEE), l_MTU -
/// l_SEE0], which holds every root of [0, l_MTU], else [0, l_MTU]. Where
/// several roots exist the hint may choose another one than no hint would.
FibreEquilibrium solveFibreEquilibrium(const MuscleModel& muscle, double l_MTU,
                                       double activation_state, double hint = NAN);

/// A muscle at rest (v_CE = v_MTU = 0) at an MTU length and activation
/// state, for either contraction model: its fibre length [m] and the force
/// the MTU pulls with [N]. The EHTM's fibre is in force equilibrium
/// (NoFibreEquilibrium if the MTU is slack); the three-element muscle's fibre
/// follows its rigid tendon, l_CE = l_MTU - l_SEE0.
///
/// Its stiffness dF_MTU/dl_MTU at the held activation state, in closed form:
/// the fibre's k_F = d(F_max q F_isom + F_PEE)/dl_CE (q through Hatze's
/// length dependence) in series with the SEE's k_SEE for the EHTM,
///   k = k_SEE k_F / (k_SEE + k_F)
/// (the fibre re-equilibrated: dl_CE/dl_MTU = k_SEE / (k_SEE + k_F)), and k_F
/// alone for the three-element muscle.
struct RestingMuscle {
  double l_CE;
  double F_MTU;
  double stiffness_N_per_m;
};
RestingMuscle restingMuscle(const MuscleModel& muscle, MuscleType type, double l_MTU,
                            double activation_state, double hint = NAN);

}  // namespace ehtm

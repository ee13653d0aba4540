#pragma once
// Activation dynamics: from the neural stimulation STIM in [0, 1] to the
// muscle activity q that scales the CE force (paper appendix C).
//
// Zajac (Eq. C14), state q:
//   dq/dt = (STIM - STIM (1 - beta_q)(q - q0) - beta_q (q - q0)) / tau_q.
//   Its steady state q* = q0 + STIM / (STIM (1 - beta_q) + beta_q) reaches q0 + 1
//   at STIM = 1; the activity handed to the CE is the state clipped to [q0, 1].
// Hatze (Eqs. C15-C17), state gamma (relative Ca2+ concentration), gamma(0) = 0:
//   dgamma/dt = m (STIM - gamma),
//   q = (q0 + (rho gamma)^3) / (1 + (rho gamma)^3),
//   rho = c eta (k - 1)/(k - l_CE/l_CEopt) l_CE/l_CEopt   (original),
//   rho = c eta l_CE/l_CEopt                              (simplified).
//   gamma is used as max(gamma, 0), and l_CE/l_CEopt at most 1.99 (the fibre
//   length guard, which keeps rho away from its pole at k).
// Constant: q is the parameter `q`; there is no state.

#include "muscle/muscle_parameters.h"

namespace ehtm {

/// 1 for Zajac and both Hatze models, 0 for the constant model.
int activationStateCount(ActivationModel model);

/// The state at rest (STIM = 0 forever): q0 for Zajac, gamma = 0 for Hatze.
double restingActivationState(const ActivationParameters& a);

/// The state that a constant `stim` settles to.
double steadyActivationState(const ActivationParameters& a, double stim);

/// Hatze's Ca2+ sensitivity rho at the relative fibre length l_CE/l_CEopt.
double hatzeSensitivity(const ActivationParameters& a, double l_CE_rel);

/// The activity q in (0, 1] for a state and relative fibre length l_CE/l_CEopt
/// (the length matters only for the Hatze models).
double activity(const ActivationParameters& a, double state, double l_CE_rel);

/// dq / d(l_CE/l_CEopt) at a held state: nonzero only for the Hatze models
/// (through rho; 0 where the length guard holds rho), for the stiffness of
/// a muscle at rest.
double activityLengthSlope(const ActivationParameters& a, double state, double l_CE_rel);

/// d(state)/dt for a stimulation in [0, 1]; 0 for the constant model.
double activationStateDerivative(const ActivationParameters& a, double state,
                                 double stim);

}  // namespace ehtm

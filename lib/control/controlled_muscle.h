#pragma once
// One muscle with the controller inside it, evaluated as pure functions: from
// its path's length and lengthening speed, its own states and its
// controller's history, every muscle quantity and its states' derivatives
// (the paper's Eqs. 1-9 as lib/muscle and control/controller.h give them).
// No Simbody: the Simbody force element (sim/muscle_force.h) and the arm's
// direct right-hand side (arm/arm_dynamics.h) both evaluate a muscle here,
// so the two agree bit for bit.
//
// States: the EHTM's fibre state z0 = l_CE / l_CEopt (of order 1, for the
// integrators' error control), dz0/dt = v_CE / l_CEopt; and, unless the
// activation is constant, the activation state (q for Zajac, gamma for
// Hatze) with its derivative from the activation dynamics at the total STIM.
// The three-element muscle has a rigid tendon: l_CE = l_MTU - l_SEE0, no
// fibre state.

#include "control/controller.h"
#include "muscle/contraction_dynamics.h"
#include "muscle/muscle_model.h"
#include "muscle/muscle_parameters.h"

namespace ehtm {

struct MuscleEvaluation {
  StimulationParts stim{};    ///< each source and the total STIM [-]
  double activation_state{};  ///< q (Zajac) or gamma (Hatze); q for constant
  double q{};                 ///< activity [-]
  double l_CE{};              ///< [m]
  double l_MTU{};             ///< [m]
  double v_MTU{};             ///< [m/s]
  /// v_CE and the element forces; the three-element muscle has no SEE or SDE
  /// (both 0) and reports its parallel damper below.
  ContractionResult forces{};
  double F_parallel_damping{};     ///< three-element muscle only [N]
  double fibre_state_rate{};       ///< dz0/dt = v_CE / l_CEopt [1/s] (EHTM only)
  double activation_state_rate{};  ///< d(activation state)/dt [1/s] (if it is a state)
};

/// Whether the muscle has a fibre state (the EHTM) and an activation state.
bool hasFibreState(MuscleType type);
bool hasActivationState(const MuscleModel& muscle);

/// Everything at time t (schedules on the piece in force at t_active), for
/// the path's l_MTU [m] and v_MTU [m/s], the fibre state z0 (ignored by the
/// three-element muscle) and the activation state (ignored if constant).
MuscleEvaluation evaluateMuscle(const MuscleModel& muscle, MuscleType type,
                                const ControllerParameters& controller, double t,
                                double t_active, const MuscleHistory& history,
                                double l_MTU, double v_MTU, double fibre_state,
                                double activation_state);

/// The delay line's sample of an evaluation at t (l_CE, v_CE, tendon force
/// and its slope).
FibreSample fibreSample(const MuscleModel& muscle, MuscleType type, double t,
                        const MuscleEvaluation& e);

}  // namespace ehtm

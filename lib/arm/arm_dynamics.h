#pragma once
// The arm's equations of motion written out for its one joint, as pure
// functions of the state vector: y' = f(t, y) without Simbody's stages.
//
// The arm (arm/arm_system.h) is one rigid forearm on a pin about a fixed axis
// a through the elbow centre p_e. With y = [q, u, each muscle's states]:
//   dq/dt = u,
//   du/dt = tau / I_a,  I_a = a . I_com a + m |a x (c - p_e)|^2
//     (the pin's one mass-matrix entry; a fixed axis has no velocity
//     product terms),
//   tau = sum_i F_MTU,i r_i(q) + tau_gravity + tau_stop + tau_damping
//         + tau_loads + tau_lock + tau_support,
// where each muscle's path gives l_MTU(q) and its moment arm r(q)
// (elbow_kinematics.h), so that v_MTU = -r u. Each muscle's states move by evaluateMuscle
// (control/controlled_muscle.h), as MuscleForce does in each realization;
// the joint stop is Simbody's MobilityLinearStop,
//   f = min(0, -k x (1 + d u)) above the range, max(0, -k x (1 - d u)) below
//   (x = q - bound),
// and the damper, loads, lock and support are the arm system's. While the
// elbow is locked (the settling hold) q and u stay: dq/dt = du/dt = 0.
//
// Why: one realization of the Simbody system costs 10-12 us, of which its
// stage and cache machinery is most (docs/performance.md); this is the same model
// evaluated directly, and tests check that it gives the Simbody system's
// derivatives to rounding at any state. The Simbody system stays the model
// of record: it builds the initial state, holds the run's state and the
// controllers' histories, and gives every output that needs forces.

#include <vector>

#include "arm/arm_model.h"
#include "arm/arm_setup.h"
#include "arm/elbow_kinematics.h"
#include "control/controlled_muscle.h"
#include "muscle/muscle_model.h"

namespace ehtm {

/// Where the arm's states sit in y: the elbow's q and u, and each muscle's
/// fibre and activation state (-1: the muscle has none).
struct ArmStateLayout {
  int size{};
  int q{}, u{};
  std::vector<int> fibre, activation;
};

/// What stays fixed over one integrator step, read from the run's state at
/// its start: the active schedule piece, the elbow's lock, and each
/// muscle's controller history (nullptr: none kept).
struct ArmStepContext {
  double t_active_s{};
  bool locked{false};
  std::vector<const MuscleHistory*> histories;
};

/// The scheduled loads' torque about the elbow [N m] (+ flexion) at time t
/// on the schedule piece active since t_active_s, the forearm at rotation R:
/// an elbow torque as given, a force at a forearm point by its moment.
double loadsTorque(const ElbowKinematics& kinematics,
                   const std::vector<ExternalLoad>& loads, double t_active_s, double t,
                   const Eigen::Matrix3d& R);

class ArmDynamics {
 public:
  ArmDynamics(const ArmModel& model, const ArmSetup& setup, ArmStateLayout layout);

  int muscleCount() const { return static_cast<int>(muscles_.size()); }
  const ArmStateLayout& layout() const { return layout_; }
  /// I_a [kg m^2].
  double inertia() const { return kinematics_.inertia(); }
  const ElbowKinematics& kinematics() const { return kinematics_; }

  /// ydot = f(t, y) (both of layout().size); each muscle's evaluation into
  /// `muscles` if given (sized to muscleCount()).
  void derivatives(const ArmStepContext& context, double t, const double* y, double* ydot,
                   std::vector<MuscleEvaluation>* muscles = nullptr) const;
  /// The delay line's sample of muscle i's evaluation at t.
  /// With `extension` (the step's continuous extension term of the whole
  /// state, ode/ode_method.h), the sample carries its fibre's (l_CE over
  /// the step that ended here).
  FibreSample sample(int i, double t, const MuscleEvaluation& e,
                     const double* extension = nullptr) const;
  const ControllerParameters& controller(int i) const { return muscles_[i].controller; }

 private:
  struct Muscle {
    MuscleModel model;
    MuscleType type;
    ControllerParameters controller;
  };
  /// Torques [N m] (+ flexion) of everything but the muscles.
  double passiveTorque(const ArmStepContext& context, double t, double q, double u,
                       const Eigen::Matrix3d& R) const;

  ArmModel model_;
  ArmSetup setup_;
  ArmStateLayout layout_;
  ElbowKinematics kinematics_;
  std::vector<Muscle> muscles_;
};

}  // namespace ehtm

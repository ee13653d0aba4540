#pragma once
// What drives the arm in one simulation: the muscles' controllers, external
// loads, gravity, a settling hold, an isometric lock and a support under the
// forearm. No Simbody here: the Simbody system (arm/arm_system.h) and the
// arm's direct right-hand side (arm/arm_dynamics.h) both read it.

#include <cmath>
#include <vector>

#include "arm/arm_model.h"
#include "common/piecewise_linear.h"
#include "control/controller.h"

namespace ehtm {

/// An external load with its own time schedule.
struct ExternalLoad {
  enum class Kind { kElbowTorque, kForearmForce };
  Kind kind{Kind::kElbowTorque};
  PiecewiseLinear schedule =
      PiecewiseLinear::constant(0.0);  ///< N m (torque) or N (force)
  Vec3d point_m{};           ///< force: point of application in the forearm frame [m]
  Vec3d direction{0, 0, 1};  ///< force: direction in the upper-arm frame (unit)
};

/// A stiff rotational spring-damper that holds the elbow at an angle (the
/// "locked" elbow of an isometric test, with a finite stiffness so that the
/// forearm's dynamics stay in the loop).
struct JointLock {
  bool enabled{false};
  double angle_rad{M_PI / 2};
  double stiffness_N_m_per_rad{2000.0};
  double damping_N_m_s_per_rad{0.5};
};

/// A support under the forearm: a unilateral stiff spring-damper that stops
/// extension below `angle_rad` until it is removed at `release_s`.
struct ForearmSupport {
  bool enabled{false};
  double angle_rad{M_PI / 2};
  double release_s{0.5};
  double stiffness_N_m_per_rad{500.0};
  double damping_N_m_s_per_rad{2.0};
};

/// What drives the arm in one simulation.
struct ArmSetup {
  std::vector<ControllerParameters> controllers;  ///< per muscle, in the model's order
  std::vector<ExternalLoad> loads;
  bool gravity{true};
  double hold_until_s{0.0};  ///< the elbow is locked until then (settling)
  JointLock joint_lock{};
  ForearmSupport support{};
};

}  // namespace ehtm

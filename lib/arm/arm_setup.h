#pragma once
// What drives the arm in one simulation: the muscles' controllers, external
// loads, gravity, a settling hold, an isometric lock and a support under the
// forearm. No Simbody here: the Simbody system (arm/arm_system.h) and the
// arm's direct right-hand side (arm/arm_dynamics.h) both read it.

#include <algorithm>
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

/// The lock's torque on the elbow at angle q [rad] and speed u [rad/s]
/// [N m]; 0 when it is off. One formula for the Simbody force and the direct
/// right-hand side.
inline double lockTorque(const JointLock& lock, double q, double u) {
  if (!lock.enabled) return 0.0;
  return -lock.stiffness_N_m_per_rad * (q - lock.angle_rad) -
         lock.damping_N_m_s_per_rad * u;
}

/// The support's torque [N m] at angle q, speed u and the clock's active
/// time: in force until the release (the active time, so that no integrator
/// stage sees it vanish mid-step), only below its angle, and never pulling.
inline double supportTorque(const ForearmSupport& support, double q, double u,
                            double t_active_s) {
  if (!support.enabled || t_active_s >= support.release_s) return 0.0;
  const double penetration = support.angle_rad - q;
  if (penetration <= 0) return 0.0;
  return std::max(0.0, support.stiffness_N_m_per_rad * penetration -
                           support.damping_N_m_s_per_rad * u);
}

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

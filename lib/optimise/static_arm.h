#pragma once
// The arm at rest, algebraically, for either muscle type (each muscle as its
// model file says: an EHTM or the three-element baseline, restingMuscle()):
// with every fibre in force equilibrium (v_CE = v_MTU = 0) at the steady
// activation of its STIM, the elbow's muscle torque at an angle is a
// function of the stimulations alone; no time integration. Its negative
// slope, the low-frequency joint stiffness (fibres re-equilibrated, the
// activation held), is in closed form from the same equilibria:
//   K = sum_i (k_i r_i^2 - F_i dr_i/dangle) - dtau_gravity/dangle,
// k_i = dF_MTU/dl_MTU of the muscle at rest, r_i = -dl_MTU/dangle. Path
// lengths, moment arms and their slopes (central differences of the
// geometry, +-kStaticStiffnessStepRad) are taken once per angle from the
// elbow's kinematics (arm/elbow_kinematics.h).

#include <vector>

#include "arm/arm_model.h"
#include "muscle/muscle_model.h"

namespace ehtm {

struct StaticBalance {
  double torque_N_m;             ///< + flexion
  double stiffness_N_m_per_rad;  ///< -d torque / d angle
};

class StaticArm {
 public:
  /// Precomputes the paths at `angle_rad` and their slopes.
  StaticArm(const ArmModel& model, double angle_rad);

  /// The muscles' elbow torque (+ flexion) and its negative slope at STIM
  /// per muscle, from one fibre equilibrium per muscle; with gravity, plus
  /// the forearm's gravity torque. NoFibreEquilibrium if a muscle has no
  /// fibre equilibrium. `hints`, if given, holds each muscle's last fibre
  /// length [m] (NaN: none; resized to the muscles) to start its root from,
  /// and gets this call's (a search passes its own from point to point).
  StaticBalance balance(const std::vector<double>& stim, bool gravity,
                        std::vector<double>* hints = nullptr) const;
  double torque(const std::vector<double>& stim, bool gravity) const {
    return balance(stim, gravity).torque_N_m;
  }
  double stiffness(const std::vector<double>& stim, bool gravity) const {
    return balance(stim, gravity).stiffness_N_m_per_rad;
  }
  /// The equilibrium fibre lengths at the angle [m] (the lambda targets, Eq. 14).
  std::vector<double> fibreLengths(const std::vector<double>& stim) const;

  double angle() const { return angle_; }

 private:
  const ArmModel& model_;
  double angle_;
  std::vector<MuscleModel> muscles_;
  std::vector<double> l_MTU_, moment_arm_, moment_arm_slope_;  // [m], [m], [m/rad]
  double gravity_torque_, gravity_torque_slope_;               // [N m], [N m/rad]
};

/// The step of the statics' central differences [rad]: of the elbow's
/// geometry here, of a model's whole torque in optimise/static_model.h.
constexpr double kStaticStiffnessStepRad = 1e-4;

}  // namespace ehtm

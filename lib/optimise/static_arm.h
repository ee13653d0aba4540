#pragma once
// The arm at rest, algebraically, for either muscle type (each muscle as its
// model file says: an EHTM or the three-element baseline, restingMuscle()):
// with every fibre in force equilibrium
// (v_CE = v_MTU = 0) at the steady activation of its STIM, the elbow's muscle
// torque at an angle is a function of the stimulations alone; no time
// integration. Its negative slope (fibres re-equilibrated at each angle, the
// activation held) is the low-frequency joint stiffness. Path lengths and
// moment arms are taken once per angle from the elbow's kinematics
// (arm/elbow_kinematics.h).

#include <vector>

#include "arm/arm_model.h"
#include "muscle/muscle_model.h"

namespace ehtm {

class StaticArm {
 public:
  /// Precomputes the paths at `angle_rad` and at angle +- h for the slope.
  StaticArm(const ArmModel& model, double angle_rad);

  /// The muscles' elbow torque [N m] (+ flexion) at STIM per muscle; with
  /// gravity, plus the forearm's gravity torque. NoFibreEquilibrium if a
  /// muscle has no fibre equilibrium.
  double torque(const std::vector<double>& stim, bool gravity) const;
  /// -d torque / d angle [N m/rad].
  double stiffness(const std::vector<double>& stim, bool gravity) const;
  /// The equilibrium fibre lengths at the angle [m] (the lambda targets, Eq. 14).
  std::vector<double> fibreLengths(const std::vector<double>& stim) const;

  double angle() const { return angle_; }

 private:
  double torqueAt(int k, const std::vector<double>& stim, bool gravity) const;

  const ArmModel& model_;
  double angle_;
  std::vector<MuscleModel> muscles_;
  // Index k = 0: angle - h, 1: angle, 2: angle + h.
  std::vector<double> l_MTU_[3], moment_arm_[3];
  double gravity_torque_[3];
};

constexpr double kStaticStiffnessStepRad = 1e-4;

}  // namespace ehtm

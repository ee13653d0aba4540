#include "optimise/static_arm.h"

#include <cmath>

#include "arm/elbow_kinematics.h"
#include "muscle/activation_dynamics.h"
#include "muscle/initial_equilibrium.h"
#include "muscle/serial_elastic_element.h"

namespace ehtm {

StaticArm::StaticArm(const ArmModel& model, double angle_rad)
    : model_(model), angle_(angle_rad) {
  const ElbowKinematics kinematics(model);
  for (const ArmMuscle& m : model.muscles)
    muscles_.emplace_back(m.params, model.name + ": " + m.id);
  for (int k = 0; k < 3; ++k) {
    const Eigen::Matrix3d R =
        kinematics.rotation(angle_rad + (k - 1) * kStaticStiffnessStepRad);
    for (int i = 0; i < kinematics.muscleCount(); ++i) {
      const PathKinematics path = kinematics.path(i, R);
      l_MTU_[k].push_back(path.length_m);
      moment_arm_[k].push_back(path.moment_arm_m);
    }
    gravity_torque_[k] = kinematics.gravityTorque(R);
  }
}

double StaticArm::torqueAt(int k, const std::vector<double>& stim, bool gravity) const {
  double torque = gravity ? gravity_torque_[k] : 0.0;
  for (std::size_t i = 0; i < muscles_.size(); ++i) {
    const double state = steadyActivationState(muscles_[i].params().activation, stim[i]);
    torque +=
        restingMuscle(muscles_[i], model_.muscles[i].type, l_MTU_[k][i], state).F_MTU *
        moment_arm_[k][i];
  }
  return torque;
}

double StaticArm::torque(const std::vector<double>& stim, bool gravity) const {
  return torqueAt(1, stim, gravity);
}

double StaticArm::stiffness(const std::vector<double>& stim, bool gravity) const {
  return -(torqueAt(2, stim, gravity) - torqueAt(0, stim, gravity)) /
         (2 * kStaticStiffnessStepRad);
}

std::vector<double> StaticArm::fibreLengths(const std::vector<double>& stim) const {
  std::vector<double> l;
  for (std::size_t i = 0; i < muscles_.size(); ++i) {
    const double state = steadyActivationState(muscles_[i].params().activation, stim[i]);
    l.push_back(
        restingMuscle(muscles_[i], model_.muscles[i].type, l_MTU_[1][i], state).l_CE);
  }
  return l;
}

}  // namespace ehtm

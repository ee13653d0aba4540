#include "optimise/static_arm.h"

#include <cmath>

#include "arm/elbow_kinematics.h"
#include "muscle/activation_dynamics.h"
#include "muscle/initial_equilibrium.h"

namespace ehtm {

StaticArm::StaticArm(const ArmModel& model, double angle_rad)
    : model_(model), angle_(angle_rad) {
  const ElbowKinematics kinematics(model);
  for (const ArmMuscle& m : model.muscles)
    muscles_.emplace_back(m.params, model.name + ": " + m.id);
  const double h = kStaticStiffnessStepRad;
  const Eigen::Matrix3d R = kinematics.rotation(angle_rad),
                        R_minus = kinematics.rotation(angle_rad - h),
                        R_plus = kinematics.rotation(angle_rad + h);
  for (int i = 0; i < kinematics.muscleCount(); ++i) {
    const PathKinematics path = kinematics.path(i, R);
    l_MTU_.push_back(path.length_m);
    moment_arm_.push_back(path.moment_arm_m);
    moment_arm_slope_.push_back((kinematics.path(i, R_plus).moment_arm_m -
                                 kinematics.path(i, R_minus).moment_arm_m) /
                                (2 * h));
  }
  gravity_torque_ = kinematics.gravityTorque(R);
  gravity_torque_slope_ =
      (kinematics.gravityTorque(R_plus) - kinematics.gravityTorque(R_minus)) / (2 * h);
}

StaticBalance StaticArm::balance(const std::vector<double>& stim, bool gravity,
                                 std::vector<double>* hints) const {
  if (hints != nullptr && hints->size() != muscles_.size())
    hints->assign(muscles_.size(), NAN);
  StaticBalance b{gravity ? gravity_torque_ : 0.0,
                  gravity ? -gravity_torque_slope_ : 0.0};
  for (std::size_t i = 0; i < muscles_.size(); ++i) {
    const double state = steadyActivationState(muscles_[i].params().activation, stim[i]);
    const RestingMuscle m = restingMuscle(muscles_[i], model_.muscles[i].type, l_MTU_[i],
                                          state, hints != nullptr ? (*hints)[i] : NAN);
    if (hints != nullptr) (*hints)[i] = m.l_CE;
    const double r = moment_arm_[i];
    b.torque_N_m += m.F_MTU * r;
    // dl_MTU/dangle = -r: the muscle's own stiffness through its moment arm,
    // and its force through the moment arm's change.
    b.stiffness_N_m_per_rad +=
        m.stiffness_N_per_m * r * r - m.F_MTU * moment_arm_slope_[i];
  }
  return b;
}

std::vector<double> StaticArm::fibreLengths(const std::vector<double>& stim) const {
  std::vector<double> l;
  for (std::size_t i = 0; i < muscles_.size(); ++i) {
    const double state = steadyActivationState(muscles_[i].params().activation, stim[i]);
    l.push_back(
        restingMuscle(muscles_[i], model_.muscles[i].type, l_MTU_[i], state).l_CE);
  }
  return l;
}

}  // namespace ehtm

#include "optimise/static_arm.h"

#include <cmath>

#include "arm/arm_system.h"
#include "arm/vec3.h"
#include "muscle/activation_dynamics.h"
#include "muscle/initial_equilibrium.h"
#include "muscle/serial_elastic_element.h"

namespace ehtm {

StaticArm::StaticArm(const ArmModel& model, double angle_rad)
    : model_(model), angle_(angle_rad) {
  ArmSetup setup = ArmSystem::openLoop(
      std::vector<PiecewiseLinear>(model.muscles.size(), PiecewiseLinear::constant(0.0)));
  const ArmSystem arm(model, setup);
  for (const ArmMuscle& m : model.muscles)
    muscles_.emplace_back(m.params, model.name + ": " + m.id);
  SimTK::State s = arm.system().getDefaultState();
  for (int k = 0; k < 3; ++k) {
    arm.forearm().setOneQ(s, 0, angle_rad + (k - 1) * kStaticStiffnessStepRad);
    arm.system().realize(s, SimTK::Stage::Position);
    for (int i = 0; i < arm.muscleCount(); ++i) {
      l_MTU_[k].push_back(arm.muscle(i).path().length(s));
      moment_arm_[k].push_back(arm.momentArm(s, i));
    }
    // Gravity torque: r_com x (m g) about the elbow axis, from Simbody's
    // mobility force of the gravity field on the forearm.
    const SimTK::Vec3 g = toSimTK(model.gravity_m_s2);
    SimTK::Vector_<SimTK::SpatialVec> body_forces(
        arm.matter().getNumBodies(), SimTK::SpatialVec(SimTK::Vec3(0), SimTK::Vec3(0)));
    const SimTK::Vec3 com = toSimTK(model.forearm.com_m);
    arm.forearm().applyForceToBodyPoint(s, com, model.forearm.mass_kg * g, body_forces);
    SimTK::Vector generalized;
    arm.matter().multiplyBySystemJacobianTranspose(s, body_forces, generalized);
    gravity_torque_[k] = generalized[0];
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

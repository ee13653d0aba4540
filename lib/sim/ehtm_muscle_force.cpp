#include "sim/ehtm_muscle_force.h"

#include <stdexcept>

#include "muscle/activation_dynamics.h"
#include "muscle/initial_equilibrium.h"

namespace ehtm {

EhtmMuscleForce::EhtmMuscleForce(const SimTK::GeneralForceSubsystem& forces, std::string name,
                                 MuscleModel muscle, std::unique_ptr<MusclePath> path,
                                 std::unique_ptr<StimulationSource> stimulation)
    : forces_(forces),
      name_(std::move(name)),
      muscle_(std::move(muscle)),
      path_(std::move(path)),
      stimulation_(std::move(stimulation)),
      has_activation_state_(activationStateCount(muscle_.params().activation.model) > 0) {}

const EhtmMuscleForce& EhtmMuscleForce::add(SimTK::GeneralForceSubsystem& forces,
                                            std::string name, MuscleModel muscle,
                                            std::unique_ptr<MusclePath> path,
                                            std::unique_ptr<StimulationSource> stimulation) {
  auto* impl = new EhtmMuscleForce(forces, std::move(name), std::move(muscle), std::move(path),
                                   std::move(stimulation));
  SimTK::Force::Custom(forces, impl);  // the subsystem takes ownership
  return *impl;
}

void EhtmMuscleForce::realizeTopology(SimTK::State& s) const {
  const MuscleParameters& p = muscle_.params();
  SimTK::Vector z_init(has_activation_state_ ? 2 : 1);
  z_init[0] = 1.0;  // l_CE = l_CEopt until equilibrateFibre or setFibreLength
  if (has_activation_state_) z_init[1] = restingActivationState(p.activation);
  z_ = forces_.allocateZ(s, z_init);
  outputs_index_ = forces_.allocateCacheEntry(s, SimTK::Stage::Dynamics,
                                              new SimTK::Value<MuscleOutputs>());
}

double EhtmMuscleForce::fibreLength(const SimTK::State& s) const {
  return forces_.getZ(s)[z_] * muscle_.params().l_CEopt;
}

void EhtmMuscleForce::setFibreLength(SimTK::State& s, double l_CE) const {
  forces_.updZ(s)[z_] = l_CE / muscle_.params().l_CEopt;
}

double EhtmMuscleForce::activationState(const SimTK::State& s) const {
  return has_activation_state_ ? forces_.getZ(s)[z_ + 1] : muscle_.params().activation.q;
}

void EhtmMuscleForce::setActivationState(SimTK::State& s, double value) const {
  if (has_activation_state_) forces_.updZ(s)[z_ + 1] = value;
}

void EhtmMuscleForce::equilibrateFibre(SimTK::State& s) const {
  const double l_MTU = path_->length(s);
  try {
    setFibreLength(s, solveFibreEquilibrium(muscle_, l_MTU, activationState(s)).l_CE);
  } catch (const std::runtime_error& e) {
    throw std::runtime_error("muscle " + name_ + ": " + e.what());
  }
}

MuscleOutputs EhtmMuscleForce::evaluate(const SimTK::State& s) const {
  const MuscleParameters& p = muscle_.params();
  MuscleOutputs o;
  const PathKinematics path = path_->kinematics(s);
  o.l_MTU = path.length;
  o.v_MTU = path.speed;
  o.l_CE = fibreLength(s);
  o.activation_state = activationState(s);
  o.q = activity(p.activation, o.activation_state, o.l_CE / p.l_CEopt);
  o.stim = stimulation_->stimulation(s, {o.l_CE, p.l_CEopt});
  o.forces = contractionDynamics(muscle_, {o.l_CE, o.l_MTU, o.v_MTU, o.q});
  return o;
}

void EhtmMuscleForce::calcForce(const SimTK::State& s,
                                SimTK::Vector_<SimTK::SpatialVec>& body_forces,
                                SimTK::Vector_<SimTK::Vec3>&, SimTK::Vector&) const {
  MuscleOutputs& o =
      SimTK::Value<MuscleOutputs>::updDowncast(forces_.updCacheEntry(s, outputs_index_)).upd();
  o = evaluate(s);
  SimTK::Vector& zdot = forces_.updZDot(s);
  zdot[z_] = o.forces.v_CE / muscle_.params().l_CEopt;
  if (has_activation_state_) {
    zdot[z_ + 1] =
        activationStateDerivative(muscle_.params().activation, o.activation_state, o.stim);
  }
  path_->applyTension(s, o.forces.F_MTU, body_forces);
}

const MuscleOutputs& EhtmMuscleForce::outputs(const SimTK::State& s) const {
  return SimTK::Value<MuscleOutputs>::downcast(forces_.getCacheEntry(s, outputs_index_)).get();
}

}  // namespace ehtm

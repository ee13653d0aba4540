#include "sim/muscle_force.h"

#include <cmath>
#include <stdexcept>

#include "common/input_error.h"

#include "muscle/activation_dynamics.h"
#include "muscle/hill3_muscle.h"
#include "muscle/initial_equilibrium.h"
#include "muscle/serial_elastic_element.h"
#include "sim/value_cast.h"

namespace ehtm {

MuscleForce::MuscleForce(const SimTK::GeneralForceSubsystem& forces, std::string name,
                         MuscleModel muscle, std::unique_ptr<MusclePath> path,
                         ControllerParameters controller, const ScheduleClock& clock,
                         MuscleType type)
    : forces_(forces),
      name_(std::move(name)),
      muscle_(std::move(muscle)),
      path_(std::move(path)),
      controller_(std::move(controller)),
      clock_(clock),
      type_(type),
      has_activation_state_(hasActivationState(muscle_)),
      activation_offset_(type == MuscleType::kEhtm ? 1 : 0),
      has_history_(needsHistory(controller_)) {}

const MuscleForce& MuscleForce::add(SimTK::GeneralForceSubsystem& forces,
                                    std::string name, MuscleModel muscle,
                                    std::unique_ptr<MusclePath> path,
                                    ControllerParameters controller, ScheduleClock& clock,
                                    MuscleType type) {
  validate(controller, "muscle " + name);
  clock.addBreakpoints(controllerBreakpoints(controller));
  // Every delayed query of a trial stage must fall inside the accepted history.
  if (historyDelay(controller) > 0)
    clock.limitStep(kMaxStepPerDelay * historyDelay(controller));
  auto* impl = new MuscleForce(forces, std::move(name), std::move(muscle),
                               std::move(path), std::move(controller), clock, type);
  SimTK::Force::Custom(forces, impl);  // the subsystem takes ownership
  return *impl;
}

void MuscleForce::realizeTopology(SimTK::State& s) const {
  const MuscleParameters& p = muscle_.params();
  SimTK::Vector z_init(activation_offset_ + (has_activation_state_ ? 1 : 0));
  if (type_ == MuscleType::kEhtm) z_init[0] = 1.0;  // l_CE = l_CEopt until equilibrated
  if (has_activation_state_)
    z_init[activation_offset_] = restingActivationState(p.activation);
  if (z_init.size() > 0) z_ = forces_.allocateZ(s, z_init);
  outputs_index_ = forces_.allocateCacheEntry(s, SimTK::Stage::Dynamics,
                                              new SimTK::Value<MuscleOutputs>());
  if (has_history_) {
    history_index_ = forces_.allocateAutoUpdateDiscreteVariable(
        s, SimTK::Stage::Dynamics, new SimTK::Value<MuscleHistory>(),
        SimTK::Stage::Dynamics);
  }
}

double MuscleForce::fibreLength(const SimTK::State& s) const {
  if (type_ == MuscleType::kHill3) return path_->length(s) - muscle_.params().l_SEE0;
  return forces_.getZ(s)[z_] * muscle_.params().l_CEopt;
}

void MuscleForce::setFibreLength(SimTK::State& s, double l_CE) const {
  if (type_ == MuscleType::kEhtm) forces_.updZ(s)[z_] = l_CE / muscle_.params().l_CEopt;
}

double MuscleForce::activationState(const SimTK::State& s) const {
  return has_activation_state_ ? forces_.getZ(s)[z_ + activation_offset_]
                               : muscle_.params().activation.q;
}

void MuscleForce::setActivationState(SimTK::State& s, double value) const {
  if (has_activation_state_) forces_.updZ(s)[z_ + activation_offset_] = value;
}

std::vector<int> MuscleForce::stateIndices(const SimTK::State& s) const {
  std::vector<int> y;
  const int n = activation_offset_ + (has_activation_state_ ? 1 : 0);
  if (n == 0) return y;
  const int first =
      s.getNQ() + s.getNU() + s.getZStart(forces_.getMySubsystemIndex()) + z_;
  for (int k = 0; k < n; ++k) y.push_back(first + k);
  return y;
}

const MuscleHistory& MuscleForce::history(const SimTK::State& s) const {
  if (!has_history_) return empty_history_;
  return valueOf<MuscleHistory>(forces_.getDiscreteVariable(s, history_index_));
}

MuscleHistory& MuscleForce::updHistory(SimTK::State& s) const {
  if (!has_history_) throw std::logic_error("muscle " + name_ + " keeps no history");
  return SimTK::Value<MuscleHistory>::updDowncast(
             forces_.updDiscreteVariable(s, history_index_))
      .upd();
}

void MuscleForce::copyHistory(const SimTK::State& from, SimTK::State& to) const {
  if (!has_history_) return;
  SimTK::Value<MuscleHistory>::updDowncast(
      forces_.updDiscreteVariable(to, history_index_))
      .upd() = history(from);
}

void MuscleForce::equilibrateFibre(SimTK::State& s) const {
  const double l_MTU = path_->length(s);
  double l_CE =
      l_MTU - muscle_.params().l_SEE0;  // the three-element muscle's rigid tendon
  if (type_ == MuscleType::kEhtm) {
    try {
      l_CE = solveFibreEquilibrium(muscle_, l_MTU, activationState(s)).l_CE;
    } catch (const NoFibreEquilibrium& e) {
      // The configuration given cannot start: an input error, not a failure.
      throw InputError("muscle " + name_ + ": " + e.what());
    }
    setFibreLength(s, l_CE);
  }
  if (has_history_) {
    // The tendon force at rest there, for the Golgi term's history.
    const double q = activity(muscle_.params().activation, activationState(s),
                              l_CE / muscle_.params().l_CEopt);
    const double F_tendon =
        type_ == MuscleType::kEhtm
            ? contractionDynamics(muscle_, {l_CE, l_MTU, 0.0, q}).F_SEE
            : hill3Forces(muscle_, l_CE, 0.0, q).F_MTU;
    MuscleHistory h;
    recordSample(controller_, {s.getTime(), l_CE, 0.0, F_tendon, 0.0}, &h);
    SimTK::Value<MuscleHistory>::updDowncast(
        forces_.updDiscreteVariable(s, history_index_))
        .upd() = h;
  }
}

MuscleOutputs MuscleForce::evaluate(const SimTK::State& s) const {
  MuscleOutputs o;
  o.path = path_->geometry(s);
  static_cast<MuscleEvaluation&>(o) = evaluateMuscle(
      muscle_, type_, controller_, s.getTime(), clock_.activeTime(s), history(s),
      o.path.length, path_->speed(s, o.path),
      type_ == MuscleType::kEhtm ? forces_.getZ(s)[z_] : 0.0, activationState(s));
  return o;
}

void MuscleForce::calcForce(const SimTK::State& s,
                            SimTK::Vector_<SimTK::SpatialVec>& body_forces,
                            SimTK::Vector_<SimTK::Vec3>&,
                            SimTK::Vector& mobility_forces) const {
  MuscleOutputs& o = updValueOf<MuscleOutputs>(forces_.updCacheEntry(s, outputs_index_));
  o = evaluate(s);
  if (type_ == MuscleType::kEhtm || has_activation_state_) {
    SimTK::Vector& zdot = forces_.updZDot(s);
    if (type_ == MuscleType::kEhtm) zdot[z_] = o.fibre_state_rate;
    if (has_activation_state_) zdot[z_ + activation_offset_] = o.activation_state_rate;
  }
  o.path.applyTension(o.forces.F_MTU, body_forces, mobility_forces);
}

void MuscleForce::realizeAcceleration(const SimTK::State& s) const {
  if (!has_history_) return;
  const MuscleOutputs& o = outputs(s);
  MuscleHistory& update =
      updValueOf<MuscleHistory>(forces_.updDiscreteVarUpdateValue(s, history_index_));
  update = history(s);  // reuses the update's capacity: no allocation once warm
  recordSample(controller_, fibreSample(muscle_, type_, s.getTime(), o), &update);
  forces_.markDiscreteVarUpdateValueRealized(s, history_index_);
}

const MuscleOutputs& MuscleForce::outputs(const SimTK::State& s) const {
  return valueOf<MuscleOutputs>(forces_.getCacheEntry(s, outputs_index_));
}

}  // namespace ehtm

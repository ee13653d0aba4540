#include "arm/arm_system.h"

#include "control/muscle_columns.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "arm/vec3.h"
#include "arm/via_point_path.h"
#include "common/input_error.h"
#include "common/units.h"
#include "muscle/activation_dynamics.h"

namespace ehtm {

namespace {

SimTK::Body::Rigid forearmBody(const ForearmSegment& f) {
  SimTK::Mat33 I;
  for (int r = 0; r < 3; ++r) {
    for (int c = 0; c < 3; ++c) I(r, c) = f.inertia_about_com_kg_m2[r][c];
  }
  const SimTK::Inertia about_com(I);
  return SimTK::Body::Rigid(
      SimTK::MassProperties(f.mass_kg, toSimTK(f.com_m),
                            about_com.shiftFromMassCenter(toSimTK(f.com_m), f.mass_kg)));
}

SimTK::Transform elbowFrame(const ElbowJoint& e) {
  return SimTK::Transform(SimTK::Rotation(SimTK::UnitVec3(toSimTK(e.axis)), SimTK::ZAxis),
                          toSimTK(e.location_m));
}

// External loads on the clock: an elbow torque or a force at a forearm point,
// as their torque about the elbow (loadsTorque, which the direct right-hand
// side takes too).
class ScheduledLoads : public SimTK::Force::Custom::Implementation {
 public:
  ScheduledLoads(const SimTK::MobilizedBody& forearm, const ArmModel& model,
                 std::vector<ExternalLoad> loads, const ScheduleClock& clock)
      : forearm_(forearm), kinematics_(model), loads_(std::move(loads)), clock_(clock) {}
  void calcForce(const SimTK::State& s, SimTK::Vector_<SimTK::SpatialVec>&,
                 SimTK::Vector_<SimTK::Vec3>&,
                 SimTK::Vector& mobility_forces) const override {
    forearm_.applyOneMobilityForce(
        s, 0,
        loadsTorque(kinematics_, loads_, clock_.activeTime(s), s.getTime(),
                    kinematics_.rotation(forearm_.getOneQ(s, 0))),
        mobility_forces);
  }
  SimTK::Real calcPotentialEnergy(const SimTK::State&) const override { return 0; }

 private:
  const SimTK::MobilizedBody& forearm_;
  ElbowKinematics kinematics_;
  std::vector<ExternalLoad> loads_;
  const ScheduleClock& clock_;
};

// The joint lock and the forearm support (see arm_system.h).
class JointRestraints : public SimTK::Force::Custom::Implementation {
 public:
  JointRestraints(const SimTK::MobilizedBody& forearm, const JointLock& lock,
                  const ForearmSupport& support, const ScheduleClock& clock)
      : forearm_(forearm), lock_(lock), support_(support), clock_(clock) {}
  void calcForce(const SimTK::State& s, SimTK::Vector_<SimTK::SpatialVec>&,
                 SimTK::Vector_<SimTK::Vec3>&,
                 SimTK::Vector& mobility_forces) const override {
    forearm_.applyOneMobilityForce(s, 0, torque(s), mobility_forces);
  }
  double lockTorque(const SimTK::State& s) const {
    return ehtm::lockTorque(lock_, forearm_.getOneQ(s, 0), forearm_.getOneU(s, 0));
  }
  double supportTorque(const SimTK::State& s) const {
    return ehtm::supportTorque(support_, forearm_.getOneQ(s, 0), forearm_.getOneU(s, 0),
                               clock_.activeTime(s));
  }
  double torque(const SimTK::State& s) const { return lockTorque(s) + supportTorque(s); }
  SimTK::Real calcPotentialEnergy(const SimTK::State&) const override { return 0; }

 private:
  const SimTK::MobilizedBody& forearm_;
  JointLock lock_;
  ForearmSupport support_;
  const ScheduleClock& clock_;
};

}  // namespace

ArmSystem::ArmSystem(const ArmModel& model, const ArmSetup& setup)
    : model_(model),
      setup_(setup),
      matter_(system_),
      forces_(system_),
      clock_(forces_),
      forearm_(matter_.Ground(), elbowFrame(model.elbow), forearmBody(model.forearm),
               elbowFrame(model.elbow)) {
  forces_.setNumberOfThreads(1);
  if (setup.controllers.size() != model.muscles.size()) {
    throw InputError("arm setup: " + std::to_string(setup.controllers.size()) +
                     " controllers for " + std::to_string(model.muscles.size()) +
                     " muscles");
  }
  const ElbowJoint& e = model.elbow;
  SimTK::Force::MobilityLinearStop(
      forces_, forearm_, SimTK::MobilizerQIndex(0), e.limit_stiffness_N_m_per_rad,
      e.limit_dissipation_s_per_rad, e.range_min_rad, e.range_max_rad);
  if (e.damping_N_m_s_per_rad > 0) {
    SimTK::Force::MobilityLinearDamper(forces_, forearm_, SimTK::MobilizerUIndex(0),
                                       e.damping_N_m_s_per_rad);
  }
  if (setup.gravity)
    SimTK::Force::UniformGravity(forces_, matter_, toSimTK(model.gravity_m_s2));
  for (std::size_t i = 0; i < model.muscles.size(); ++i) {
    const ArmMuscle& m = model.muscles[i];
    muscles_.push_back(&MuscleForce::add(
        forces_, m.id, MuscleModel(m.params, model.name + ": " + m.id),
        std::make_unique<ViaPointPath>(matter_.Ground(), forearm_, ElbowRoute(m)),
        setup.controllers[i], clock_, m.type));
  }
  for (const ExternalLoad& load : setup.loads)
    clock_.addBreakpoints(load.schedule.breakpoints());
  if (!setup.loads.empty()) {
    SimTK::Force::Custom(forces_,
                         new ScheduledLoads(forearm_, model, setup.loads, clock_));
  }
  if (setup.hold_until_s > 0) clock_.addBreakpoints({setup.hold_until_s});
  if (setup.joint_lock.enabled || setup.support.enabled) {
    auto* restraints =
        new JointRestraints(forearm_, setup.joint_lock, setup.support, clock_);
    SimTK::Force::Custom(forces_, restraints);  // the subsystem takes ownership
    restraints_ = restraints;
    if (setup.support.enabled) clock_.addBreakpoints({setup.support.release_s});
  }
  system_.realizeTopology();
  const SimTK::State& s = system_.getDefaultState();
  ArmStateLayout layout;
  layout.size = s.getNY();
  layout.q = forearm_.getFirstQIndex(s);
  layout.u = s.getNQ() + forearm_.getFirstUIndex(s);
  for (const MuscleForce* m : muscles_) {
    const std::vector<int> own = m->stateIndices(s);
    std::size_t k = 0;
    layout.fibre.push_back(m->type() == MuscleType::kEhtm ? own.at(k++) : -1);
    layout.activation.push_back(k < own.size() ? own[k] : -1);
  }
  dynamics_ = std::make_unique<const ArmDynamics>(model, setup, layout);
}

ArmStepContext ArmSystem::stepContext(const SimTK::State& s) const {
  ArmStepContext c;
  updateStepContext(s, c);
  return c;
}

void ArmSystem::updateStepContext(const SimTK::State& s, ArmStepContext& c) const {
  c.t_active_s = clock_.activeTime(s);
  c.locked = forearm_.isLocked(s);
  c.histories.resize(muscles_.size());
  for (std::size_t i = 0; i < muscles_.size(); ++i)
    c.histories[i] = muscles_[i]->keepsHistory() ? &muscles_[i]->history(s) : nullptr;
}

SimTK::State ArmSystem::initialState(double angle_rad,
                                     const std::vector<double>& activation_states) const {
  const ElbowJoint& e = model_.elbow;
  if (!(angle_rad >= e.range_min_rad && angle_rad <= e.range_max_rad)) {
    throw InputError(model_.name + ": start angle " +
                     formatNumber(angle_rad * kDegPerRad) +
                     " deg is outside the elbow's range [" +
                     formatNumber(e.range_min_rad * kDegPerRad) + ", " +
                     formatNumber(e.range_max_rad * kDegPerRad) + "] deg");
  }
  SimTK::State s = system_.getDefaultState();
  s.setTime(0.0);
  forearm_.setOneQ(s, 0, angle_rad);
  forearm_.setOneU(s, 0, 0.0);
  for (int i = 0; i < muscleCount(); ++i) {
    const double state = activation_states.empty()
                             ? restingActivationState(model_.muscles[i].params.activation)
                             : activation_states.at(i);
    muscles_[i]->setActivationState(s, state);
  }
  system_.realize(s, SimTK::Stage::Position);
  for (const MuscleForce* m : muscles_) {
    try {
      m->equilibrateFibre(s);
    } catch (const InputError& err) {
      throw InputError((model_.source.empty() ? model_.name : model_.source) + " at " +
                       formatNumber(angle_rad * kDegPerRad) + " deg: " + err.what() +
                       " (check the muscle's path and path_length_offset_m)");
    }
  }
  if (setup_.hold_until_s > 0) {
    forearm_.lock(s);
    system_.realize(s, SimTK::Stage::Position);
  }
  return s;
}

ArmSetup ArmSystem::openLoop(const std::vector<PiecewiseLinear>& stimulation) {
  ArmSetup setup;
  for (const PiecewiseLinear& stim : stimulation) {
    ControllerParameters alpha;
    alpha.stim_open = stim;
    setup.controllers.push_back(alpha);
  }
  return setup;
}

SimulationStats ArmSystem::runAngles(
    const SimTK::State& initial, const IntegratorSettings& integrator, double end_time_s,
    double dt_out_s,
    const std::function<void(double t, double angle_rad, double speed_rad_s)>& out)
    const {
  // y = [q, u, z]: the elbow's one q and one u, where the state puts them.
  const int q = forearm_.getFirstQIndex(initial);
  const int u = initial.getNQ() + forearm_.getFirstUIndex(initial);
  RunHooks hooks = runHooks();
  hooks.state_output_indices = {q, u};
  hooks.output_values = 3;
  hooks.state_output = [&](double t, const std::vector<double>& y) {
    out(t, y[0], y[1]);
  };
  return runSimulation(
      system_, initial, clock_, integrator, end_time_s, dt_out_s,
      [](const SimTK::State&) {}, hooks);
}

RunHooks ArmSystem::runHooks() const {
  const double hold = setup_.hold_until_s;
  RunHooks hooks;
  hooks.on_breakpoint = [this, hold](SimTK::State& s, double t) {
    if (hold > 0 && t == hold) {
      forearm_.unlock(s);
      return SimTK::Stage::Instance;
    }
    return SimTK::Stage::Time;
  };
  hooks.sync_scratch = [this](const SimTK::State& from, SimTK::State& to) {
    for (const MuscleForce* m : muscles_) m->copyHistory(from, to);
  };
  addJacobianHooks(hooks);
  addDirectHooks(hooks);
  return hooks;
}

void ArmSystem::addJacobianHooks(RunHooks& hooks) const {
  // The Rosenbrock-W method's matrix in 2 + (states per muscle) evaluations:
  // the elbow's q and u alone (whole columns), then the k-th state of every
  // muscle at once, each read from its own muscle's rows only. The muscles'
  // pull on the forearm (the u row's muscle columns, which a group's shared
  // u row mixes up) comes from each muscle's tension instead: its change
  // times the forearm's acceleration per newton (moment arm over inertia; 0
  // while the elbow is locked). Left out, the steps were 2.3 times as many.
  const SimTK::State& s = system_.getDefaultState();
  const int q = forearm_.getFirstQIndex(s), u = s.getNQ() + forearm_.getFirstUIndex(s);
  hooks.jacobian_groups.push_back({{q}, {{}}});
  hooks.jacobian_groups.push_back({{u}, {{}}});
  std::vector<std::vector<int>> own;
  for (const MuscleForce* m : muscles_) own.push_back(m->stateIndices(s));
  for (std::size_t i = 0; i < muscles_.size(); ++i) {
    if (own[i].empty()) continue;
    const MuscleForce* m = muscles_[i];
    hooks.jacobian_tensions.push_back(
        {own[i],
         {u},
         [m](const SimTK::State& st) { return m->outputs(st).forces.F_MTU; },
         [this, i](const SimTK::State& st) {
           if (forearm_.isLocked(st)) return std::vector<double>{0.0};
           SimTK::Vector tau(1, momentArm(st, static_cast<int>(i))), udot;
           matter_.multiplyByMInv(st, tau, udot);
           return std::vector<double>{udot[0]};
         }});
  }
  for (JacobianGroup& g : ownStateGroups(own))
    hooks.jacobian_groups.push_back(std::move(g));
}

void ArmSystem::addDirectHooks(RunHooks& hooks) const {
  // The direct right-hand side (arm/arm_dynamics.h). It keeps its last
  // evaluation: for dormand_prince that is the accepted point's (its last
  // stage), whose samples accept() records without evaluating again.
  struct Direct {
    ArmStepContext context;
    double t{};
    std::vector<double> y, ydot;
    std::vector<MuscleEvaluation> muscles, recorded;
    bool valid{false};
  };
  auto d = std::make_shared<Direct>();
  const int n = dynamics_->layout().size;
  d->y.resize(n);
  d->ydot.resize(n);
  d->muscles.resize(muscles_.size());
  d->recorded.resize(muscles_.size());
  hooks.direct.prepare = [this, d](const SimTK::State& st) {
    updateStepContext(st, d->context);
    d->valid = false;
  };
  hooks.direct.derivative = [this, d, n](double t, const double* y, double* ydot) {
    d->valid = false;
    dynamics_->derivatives(d->context, t, y, ydot, &d->muscles);
    d->t = t;
    std::copy(y, y + n, d->y.begin());
    d->valid = true;
    return true;
  };
  hooks.direct.accept = [this, d, n](SimTK::State& st, double t, const double* y,
                                     const double* extension) {
    // The last evaluation if it was at this point (the step's end: the
    // method's last stage); else one here.
    long evaluations = 0;
    const std::vector<MuscleEvaluation>* at = &d->muscles;
    if (!d->valid || d->t != t || !std::equal(y, y + n, d->y.begin())) {
      dynamics_->derivatives(d->context, t, y, d->ydot.data(), &d->recorded);
      at = &d->recorded;
      evaluations = 1;
    }
    for (std::size_t i = 0; i < muscles_.size(); ++i) {
      if (!muscles_[i]->keepsHistory()) continue;
      recordSample(dynamics_->controller(static_cast<int>(i)),
                   dynamics_->sample(static_cast<int>(i), t, (*at)[i], extension),
                   &muscles_[i]->updHistory(st));
    }
    return evaluations;
  };
}

SimulationStats ArmSystem::run(const SimTK::State& initial,
                               const IntegratorSettings& integrator, double end_time_s,
                               double dt_out_s, const OutputCallback& out,
                               SimTK::Stage output_stage) const {
  RunHooks hooks = runHooks();
  hooks.output_stage = output_stage;
  // The fullest row a caller writes: the arm's and every muscle's columns.
  hooks.output_values = 3 + static_cast<long>(muscleColumns().size() * muscles_.size());
  return runSimulation(system_, initial, clock_, integrator, end_time_s, dt_out_s, out,
                       hooks);
}

double ArmSystem::momentArm(const SimTK::State& s, int i) const {
  return unitGeneralizedForces(
      matter_, s, muscles_[i]->path().geometry(s))[forearm_.getFirstUIndex(s)];
}

double ArmSystem::lockTorque(const SimTK::State& s) const {
  return restraints_ == nullptr
             ? 0.0
             : static_cast<const JointRestraints*>(restraints_)->lockTorque(s);
}

double ArmSystem::muscleTorque(const SimTK::State& s) const {
  double torque = 0.0;
  for (int i = 0; i < muscleCount(); ++i)
    torque += muscles_[i]->outputs(s).forces.F_MTU * momentArm(s, i);
  return torque;
}

}  // namespace ehtm

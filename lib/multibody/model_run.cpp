#include "multibody/model_run.h"

#include <algorithm>
#include <memory>

#include "common/motion_file.h"
#include "common/output_file.h"
#include "common/units.h"
#include "control/muscle_columns.h"
#include "multibody/model_path.h"
#include "multibody/simbody_model.h"
#include "sim/muscle_force.h"
#include "sim/schedule_clock.h"

namespace ehtm {

namespace {

// The protocol's loads: each schedule's value as a generalized force on its
// coordinate.
class CoordinateLoads final : public SimTK::Force::Custom::Implementation {
 public:
  CoordinateLoads(const SimbodyModel& model, std::vector<CoordinateLoad> loads,
                  const ScheduleClock& clock)
      : model_(model), loads_(std::move(loads)), clock_(clock) {}
  void calcForce(const SimTK::State& s, SimTK::Vector_<SimTK::SpatialVec>&,
                 SimTK::Vector_<SimTK::Vec3>&, SimTK::Vector& mobility) const override {
    const double t_active = clock_.activeTime(s);
    for (const CoordinateLoad& l : loads_)
      model_.addCoordinateForce(s, l.coordinate,
                                l.schedule.valueOnPiece(t_active, s.getTime()), mobility);
  }
  SimTK::Real calcPotentialEnergy(const SimTK::State&) const override { return 0; }

 private:
  const SimbodyModel& model_;
  std::vector<CoordinateLoad> loads_;
  const ScheduleClock& clock_;
};

bool rotational(const Coordinate& c) {
  return c.kind == CoordinateKind::kRotational;
}

// What the model gives the Rosenbrock-W method for its matrix (as the
// elbow does, arm/arm_system.cpp): each q and u column alone, then the k-th
// state of every muscle at once, read from its own muscle's rows; each
// muscle's pull on the u rows from its tension, times the rows' acceleration
// per newton of tension (M^-1 times the path's generalized unit forces, at
// the base state).
void addJacobianHooks(const SimbodyModel& m,
                      const std::vector<const MuscleForce*>& muscles,
                      const std::vector<const ModelPath*>& paths, RunHooks& hooks) {
  const SimTK::State& s = m.system().getDefaultState();
  for (int i = 0; i < s.getNQ() + s.getNU(); ++i)
    hooks.jacobian_groups.push_back({{i}, {{}}});
  std::vector<int> u_rows;
  for (int u = 0; u < s.getNU(); ++u) u_rows.push_back(s.getNQ() + u);
  std::vector<std::vector<int>> own;
  for (const MuscleForce* f : muscles) own.push_back(f->stateIndices(s));
  for (std::size_t i = 0; i < muscles.size(); ++i) {
    if (own[i].empty()) continue;
    const MuscleForce* f = muscles[i];
    const ModelPath* path = paths[i];
    hooks.jacobian_tensions.push_back(
        {own[i], u_rows,
         [f](const SimTK::State& st) { return f->outputs(st).forces.F_MTU; },
         [&m, path](const SimTK::State& st) {
           SimTK::Vector udot;
           m.matter().multiplyByMInv(
               st, path->unitGeneralizedForces(st, path->geometry(st)), udot);
           std::vector<double> gains(static_cast<std::size_t>(udot.size()));
           for (int u = 0; u < udot.size(); ++u)
             gains[static_cast<std::size_t>(u)] = udot[u];
           return gains;
         }});
  }
  for (JacobianGroup& g : ownStateGroups(own))
    hooks.jacobian_groups.push_back(std::move(g));
}

}  // namespace

std::vector<std::string> modelRunColumns(const MultibodyModel& model) {
  std::vector<std::string> cols{"t"};
  for (const Coordinate& c : model.coordinates) {
    const std::string unit = rotational(c) ? "_deg" : "_m";
    cols.push_back(c.name + unit);
    cols.push_back(c.name + unit + "_s");
  }
  for (const ModelMuscle& m : model.muscles)
    appendMuscleColumnNames(muscleColumns(), m.name, &cols);
  return cols;
}

SimulationStats runModel(const MultibodyModel& source,
                         const std::vector<MuscleParameters>& params,
                         const ModelProtocol& protocol,
                         const std::function<void(const std::vector<double>&)>& row) {
  MultibodyModel model = source;
  if (!protocol.gravity) model.gravity_m_s2 = {0, 0, 0};
  SimbodyModel m(model);
  ScheduleClock clock(m.forces());
  std::vector<const MuscleForce*> muscles;
  std::vector<const ModelPath*> paths;  // owned by their muscles
  for (std::size_t i = 0; i < params.size(); ++i) {
    auto path = std::make_unique<ModelPath>(m, static_cast<int>(i));
    paths.push_back(path.get());
    muscles.push_back(&MuscleForce::add(
        m.forces(), model.muscles[i].name, MuscleModel(params[i]), std::move(path),
        protocol.controllers.at(i), clock, model.muscles[i].type));
  }
  std::vector<double> load_times;
  for (const CoordinateLoad& l : protocol.loads)
    for (double t : l.schedule.breakpoints()) load_times.push_back(t);
  clock.addBreakpoints(load_times);
  SimTK::Force::Custom(m.forces(), new CoordinateLoads(m, protocol.loads, clock));

  SimTK::State s = m.defaultState();
  s.setTime(0.0);
  m.setPosture(s, protocol.start_posture);
  for (std::size_t i = 0; i < muscles.size(); ++i)
    muscles[i]->setActivationState(
        s, initialActivationState(params[i].activation, protocol.controllers[i],
                                  protocol.initial_activation));
  m.system().realize(s, SimTK::Stage::Position);
  for (const MuscleForce* f : muscles) {
    try {
      f->equilibrateFibre(s);
    } catch (const InputError& err) {
      throw InputError(model.source + " at the start posture: " + err.what());
    }
  }

  RunHooks hooks;
  addJacobianHooks(m, muscles, paths, hooks);
  hooks.sync_scratch = [&](const SimTK::State& from, SimTK::State& to) {
    for (const MuscleForce* f : muscles) f->copyHistory(from, to);
  };
  std::vector<double> values;
  return runSimulation(
      m.system(), s, clock, protocol.integrator, protocol.duration_s, protocol.dt_out_s,
      [&](const SimTK::State& x) {
        values = {x.getTime()};
        for (std::size_t c = 0; c < model.coordinates.size(); ++c) {
          const double scale = rotational(model.coordinates[c]) ? kDegPerRad : 1.0;
          values.push_back(m.coordinate(x, static_cast<int>(c)) * scale);
          values.push_back(m.speed(x, static_cast<int>(c)) * scale);
        }
        for (const MuscleForce* f : muscles)
          appendMuscleColumnValues(muscleColumns(), f->outputs(x), &values);
        row(values);
      },
      hooks);
}

SimulationStats simulateModelCsv(
    const MultibodyModel& model, const std::vector<MuscleParameters>& muscles,
    const ModelProtocol& protocol, const std::string& path,
    const std::function<void(const std::vector<double>&)>& also) {
  CsvFile csv(path, modelRunColumns(model));
  std::vector<std::string> coordinates;
  for (const Coordinate& c : model.coordinates) coordinates.push_back(c.name);
  MotionFile mot(motionPathBeside(path), model.name, coordinates);
  std::vector<double> values(coordinates.size());
  const SimulationStats stats =
      runModel(model, muscles, protocol, [&](const std::vector<double>& r) {
        csv.row(r);
        for (std::size_t c = 0; c < values.size(); ++c) values[c] = r[1 + 2 * c];
        mot.row(r[0], values);
        if (also) also(r);
      });
  csv.commit();  // every row whole, also when the run failed part way
  mot.commit();
  return stats;
}

}  // namespace ehtm

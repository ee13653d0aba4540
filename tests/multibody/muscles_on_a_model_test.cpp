// EHTMs on a read model: Arm26's six muscles as MuscleForces over their
// ModelPaths (with their wrap objects) at a constant STIM of 0.3. The arm comes
// to rest where, in each coordinate, the muscles' generalized forces (their
// tensions through the path's virtual work) balance gravity's (minus the
// potential energy's slope, by central differences).

#include <gtest/gtest.h>

#include <cmath>

#include "model/model_muscles.h"
#include "model/osim_reader.h"
#include "multibody/model_path.h"
#include "multibody/simbody_model.h"
#include "sim/muscle_force.h"
#include "sim/run_simulation.h"
#include "sim/schedule_clock.h"
#include "test_support.h"

namespace ehtm {
namespace {

TEST(MusclesOnAModel, Arm26ComesToRestWhereItsMusclesBalanceGravity) {
  const OsimModel read = readOsim(test::sourcePath("models/opensim/arm26.osim"));
  SimbodyModel m(read.model);
  ScheduleClock clock(m.forces());
  const std::vector<MuscleParameters> params =
      ehtmMuscles(read.model, nlohmann::json(), "none");
  std::vector<const MuscleForce*> muscles;
  for (std::size_t i = 0; i < params.size(); ++i) {
    ControllerParameters c;
    c.stim_open = PiecewiseLinear::parse("0:0.3", "stim");
    muscles.push_back(
        &MuscleForce::add(m.forces(), read.model.muscles[i].name, MuscleModel(params[i]),
                          std::make_unique<ModelPath>(m, static_cast<int>(i)), c, clock));
  }
  SimTK::State s = m.defaultState();
  m.setCoordinate(s, 0, 0.3);
  m.setCoordinate(s, 1, 1.2);
  m.system().realize(s, SimTK::Stage::Position);
  for (const MuscleForce* f : muscles) f->equilibrateFibre(s);
  IntegratorSettings integrator;
  integrator.kind = IntegratorKind::kRungeKuttaMerson;
  integrator.accuracy = 1e-8;
  SimTK::State end;
  const SimulationStats stats =
      runSimulation(m.system(), s, clock, integrator, 4.0, 4.0,
                    [&](const SimTK::State& x) { end = x; }, {});
  ASSERT_FALSE(stats.failed) << stats.failure;
  m.system().realize(end, SimTK::Stage::Dynamics);
  for (int c = 0; c < 2; ++c) {
    SCOPED_TRACE(read.model.coordinates[static_cast<std::size_t>(c)].name);
    EXPECT_LT(std::fabs(m.speed(end, c)), 1e-3);  // at rest
    double muscle = 0;
    for (const MuscleForce* f : muscles) {
      SimTK::Vector_<SimTK::SpatialVec> body(
          m.matter().getNumBodies(), SimTK::SpatialVec(SimTK::Vec3(0), SimTK::Vec3(0)));
      SimTK::Vector mobility(end.getNU(), 0.0), generalized;
      f->path().geometry(end).applyTension(f->outputs(end).forces.F_MTU, body, mobility);
      m.matter().multiplyBySystemJacobianTranspose(end, body, generalized);
      muscle += generalized[m.uIndex(end, c)] + mobility[m.uIndex(end, c)];
    }
    const double h = 1e-6;
    SimTK::State t = end;
    m.setCoordinate(t, c, m.coordinate(end, c) + h);
    m.system().realize(t, SimTK::Stage::Dynamics);
    const double up = m.system().calcPotentialEnergy(t);
    m.setCoordinate(t, c, m.coordinate(end, c) - h);
    m.system().realize(t, SimTK::Stage::Dynamics);
    const double gravity = -(up - m.system().calcPotentialEnergy(t)) / (2 * h);
    EXPECT_GT(std::fabs(gravity), 0.5);  // a posture that gravity pulls on
    EXPECT_NEAR(muscle + gravity, 0.0, 1e-4 * std::fabs(gravity));
  }
}

}  // namespace
}  // namespace ehtm

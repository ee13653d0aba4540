#include "optimise/equilibrium_search.h"

#include <gtest/gtest.h>

#include "arm_fixtures.h"
#include "common/units.h"

#include <cmath>
#include <string>

#include "arm/arm_system.h"
#include "common/input_error.h"
#include "muscle/activation_dynamics.h"
#include "muscle/initial_equilibrium.h"
#include "muscle/serial_elastic_element.h"
#include "optimise/static_arm.h"
#include "optimise/transfer.h"

namespace ehtm {
namespace {

SearchOptions quietOptions() {
  SearchOptions o;
  o.quiet = true;
  o.starts = 3;
  return o;
}

// A two-muscle arm (brachialis and the lateral triceps of the female arm, no
// gravity). For a fixed flexor stimulation, the extensor stimulation that
// balances the elbow is found here independently: moment arms by finite
// differences of the path lengths, fibre equilibria from lib/muscle, and a
// bisection on the extensor stimulation.
TEST(EquilibriumSearch, TwoMuscleToyArmMatchesADirectRootSolve) {
  ArmModel toy = test::femaleArm();
  toy.muscles = {toy.muscles[toy.muscleIndex("BRAC")],
                 toy.muscles[toy.muscleIndex("TRLA")]};
  toy.muscles[1].group = "EXT";
  const double angle = 80 * kRadPerDeg, flexor_stim = 0.2;

  const ArmSystem arm(toy, ArmSystem::openLoop({PiecewiseLinear::constant(0),
                                                PiecewiseLinear::constant(0)}));
  SimTK::State s = arm.system().getDefaultState();
  const auto length = [&](int i, double q) {
    arm.forearm().setOneQ(s, 0, q);
    arm.system().realize(s, SimTK::Stage::Position);
    return arm.muscle(i).path().length(s);
  };
  const auto muscleTorque = [&](int i, double stim) {
    const MuscleModel m(toy.muscles[i].params);
    const double l = length(i, angle);
    const double r = -(length(i, angle + 1e-6) - length(i, angle - 1e-6)) / 2e-6;
    const double state = steadyActivationState(m.params().activation, stim);
    return serialElasticForce(m, l - solveFibreEquilibrium(m, l, state).l_CE) * r;
  };
  const double flexor_torque = muscleTorque(0, flexor_stim);
  double lo = 0, hi = 1;
  ASSERT_GT(flexor_torque + muscleTorque(1, lo), 0);
  ASSERT_LT(flexor_torque + muscleTorque(1, hi), 0);
  for (int k = 0; k < 60; ++k) {
    const double mid = 0.5 * (lo + hi);
    (flexor_torque + muscleTorque(1, mid) > 0 ? lo : hi) = mid;
  }
  const double expected = 0.5 * (lo + hi);

  SearchOptions o = quietOptions();
  o.criterion = Criterion::kEffort;
  o.fixed_groups = {{"BRAC", flexor_stim}};
  const SearchReport r = findEquilibria(toy, {80.0}, o);
  ASSERT_EQ(r.eps.equilibria.size(), 1u);
  EXPECT_NEAR(r.eps.equilibria[0].group_stimulation.at("EXT"), expected, 1e-5);
  EXPECT_TRUE(r.all_verified);
}

TEST(EquilibriumSearch, FemaleArmReachesTheThreeAnglesAndTheFileHoldsAgain) {
  const ArmModel model = test::femaleArm();
  const SearchOptions o = quietOptions();
  const SearchReport r = findEquilibria(model, {45, 95, 145}, o);
  ASSERT_TRUE(r.all_verified);
  const std::string path = ::testing::TempDir() + "/viva_eps.json";
  writeEpsFile(r.eps, path);
  const EquilibriumSet back = readEpsFile(path, model);
  ASSERT_EQ(back.equilibria.size(), 3u);
  for (std::size_t i = 0; i < 3; ++i) {
    EquilibriumPoint p = back.equilibria[i];
    EXPECT_NEAR(p.achieved_angle_deg, p.target_deg, o.eps_angle_deg);
    EXPECT_LT(std::fabs(p.achieved_speed_deg_s), o.eps_speed_deg_s);
    // Simulated again from the file, it holds.
    ASSERT_TRUE(verifyEquilibrium(model, o, &p)) << p.target_deg;
    EXPECT_NEAR(p.achieved_angle_deg, r.eps.equilibria[i].achieved_angle_deg, 1e-9);
    // Round trip of every number.
    EXPECT_EQ(p.stimulation, r.eps.equilibria[i].stimulation);
    EXPECT_EQ(p.lambda_m, r.eps.equilibria[i].lambda_m);
    for (const auto& [id, l] : p.lambda_m) EXPECT_GT(l, 0.0) << id;
  }
}

// The starts of each target run in parallel; the best is chosen in the
// starts' order, so the threads change neither the point nor the counts.
TEST(EquilibriumSearch, TheResultDoesNotDependOnTheNumberOfThreads) {
  const ArmModel model = test::femaleArm();
  SearchOptions o = quietOptions();
  o.threads = 1;
  const SearchReport one = findEquilibria(model, {95, 145}, o);
  o.threads = 3;
  const SearchReport three = findEquilibria(model, {95, 145}, o);
  ASSERT_EQ(one.eps.equilibria.size(), 2u);
  ASSERT_EQ(three.eps.equilibria.size(), 2u);
  for (std::size_t i = 0; i < 2; ++i) {
    EXPECT_EQ(one.eps.equilibria[i].stimulation, three.eps.equilibria[i].stimulation);
    EXPECT_EQ(one.eps.equilibria[i].lambda_m, three.eps.equilibria[i].lambda_m);
  }
  EXPECT_EQ(one.evaluations, three.evaluations);
  EXPECT_EQ(one.failures, three.failures);
}

TEST(EquilibriumSearch, StiffnessCriterionGivesTheSmallerDisturbanceDisplacement) {
  const ArmModel model = test::femaleArm();
  SearchOptions o = quietOptions();
  const double stiff =
      findEquilibria(model, {95}, o).eps.equilibria[0].disturbance_displacement_deg;
  o.criterion = Criterion::kEffort;
  const double effort =
      findEquilibria(model, {95}, o).eps.equilibria[0].disturbance_displacement_deg;
  EXPECT_GT(stiff, 0.0);
  EXPECT_LT(stiff, effort);
}

TEST(EquilibriumSearch, BadInputIsAClearError) {
  const ArmModel model = test::femaleArm();
  try {
    findEquilibria(model, {170}, quietOptions());
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("170"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("[0, 150] deg"), std::string::npos) << e.what();
  }
  EXPECT_THROW(criterionNames().parse("comfort", "--criterion", "criterion"), InputError);
  SearchOptions o = quietOptions();
  o.fixed_groups = {{"DELT", 0.1}};
  EXPECT_THROW(findEquilibria(model, {95}, o), InputError);
}

TEST(Transfer, ScalesLambdaByTheRatioOfOptimalMtuLengths) {
  ArmMuscle from, to;
  from.params = withTable1Defaults(283, 0.10918, 0.19362);
  to.params = withTable1Defaults(624, 0.11930, 0.21158);
  EXPECT_NEAR(lambdaScale(from, to), (0.11930 + 0.21158) / (0.10918 + 0.19362), 1e-15);
}

TEST(Transfer, ThreeIterationsImproveOnTheFirstAtEveryEquilibrium) {
  const ArmModel female = test::femaleArm();
  const ArmModel male = test::maleArm();
  const SearchReport r = findEquilibria(female, {45, 95, 145}, quietOptions());
  const TransferResult t = transferEquilibria(female, r.eps, male, TransferSettings{});
  ASSERT_EQ(t.angle_error_deg.size(), 3u);
  for (std::size_t e = 0; e < 3; ++e) {
    EXPECT_LT(t.angle_error_deg[2][e], t.angle_error_deg[0][e])
        << r.eps.equilibria[e].target_deg;
  }
  EXPECT_EQ(t.eps.model, male.name);
}

}  // namespace
}  // namespace ehtm

namespace ehtm {
namespace {

// The static pre-solve uses each muscle's own contraction model: equilibria of
// three-element muscles hold in their own (three-element) dynamics.
TEST(EquilibriumSearch, ThreeElementMusclesAreSolvedWithTheirOwnStatics) {
  ArmModel model = test::twoMuscleArm();
  for (ArmMuscle& m : model.muscles) m.type = MuscleType::kHill3;
  SearchOptions o;
  o.quiet = true;
  o.starts = 1;
  const SearchReport r = findEquilibria(model, {90}, o);
  EXPECT_TRUE(r.all_verified);
  EXPECT_NEAR(r.eps.equilibria[0].achieved_angle_deg, 90.0, 0.5);
  // The lambda targets are the rigid-tendon fibre lengths l_MTU - l_SEE0.
  const StaticArm arm(model, 90 * kRadPerDeg);
  const std::vector<double> l = arm.fibreLengths({0.1, 0.1});
  const ArmSystem system(model, ArmSystem::openLoop({PiecewiseLinear::constant(0.1),
                                                     PiecewiseLinear::constant(0.1)}));
  SimTK::State s = system.initialState(90 * kRadPerDeg);
  for (int i = 0; i < 2; ++i) {
    EXPECT_NEAR(l[i], system.muscle(i).path().length(s) - model.muscles[i].params.l_SEE0,
                1e-12);
  }
}

}  // namespace
}  // namespace ehtm

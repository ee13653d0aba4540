// lib/optimise/static_model and model_equilibrium: the generalized forces at
// rest of a read model. On the elbow format read as a model they are the
// elbow's own StaticArm torque and stiffness; their gravity part is -dV/dq
// of Simbody's potential energy, through the leg's patella coupler too; the
// equilibria found over Arm26's postures balance every free coordinate and
// hold in simulation; the equilibrium file of postures reads back and is
// told apart from an elbow's; they transfer to a stronger Arm26.

#include <gtest/gtest.h>

#include <cmath>
#include <nlohmann/json.hpp>

#include "arm/arm_model.h"
#include "common/units.h"
#include "multibody/elbow_model.h"
#include "multibody/model_file.h"
#include "optimise/eps_file.h"
#include "optimise/model_equilibrium.h"
#include "optimise/static_arm.h"
#include "optimise/static_model.h"
#include "optimise/transfer.h"
#include "test_support.h"

namespace ehtm {
namespace {

std::vector<double> at(const MultibodyModel& m,
                       std::initializer_list<std::pair<const char*, double>> values) {
  std::vector<double> q;
  for (const Coordinate& c : m.coordinates) q.push_back(c.default_value);
  for (const auto& [name, value] : values)
    q[static_cast<std::size_t>(m.coordinateIndex(name))] = value;
  return q;
}

TEST(StaticModel, TheElbowReadAsAModelHasTheElbowsTorqueAndStiffness) {
  for (const std::string& file : {test::kFemaleArm, test::kMaleArm}) {
    const ArmModel arm = readArmModel(test::sourcePath(file));
    const MultibodyModel model = multibodyModel(arm);
    const SimbodyModel system(model);
    test::Random random(11);
    for (int k = 0; k < 5; ++k) {
      const double angle = random.uniform(0.2, 2.4);
      std::vector<double> stim;
      for (std::size_t i = 0; i < arm.muscles.size(); ++i)
        stim.push_back(random.uniform(0.0, 1.0));
      const StaticArm elbow(arm, angle);
      const StaticModel statics(system, muscleParameters(arm), {angle});
      for (bool gravity : {false, true}) {
        const double torque = elbow.torque(stim, gravity);
        EXPECT_NEAR(statics.force(stim, gravity)[0], torque,
                    1e-9 * (1 + std::fabs(torque)))
            << file << " at " << angle;
        EXPECT_NEAR(statics.stiffness(stim, gravity)[0], elbow.stiffness(stim, gravity),
                    1e-5 * (1 + std::fabs(elbow.stiffness(stim, gravity))));
        EXPECT_NEAR(statics.weakestStiffness(stim, gravity),
                    elbow.stiffness(stim, gravity),
                    1e-5 * (1 + std::fabs(elbow.stiffness(stim, gravity))));
      }
      const std::vector<double> a = elbow.fibreLengths(stim),
                                b = statics.fibreLengths(stim);
      for (std::size_t i = 0; i < a.size(); ++i) EXPECT_NEAR(b[i], a[i], 1e-12);
    }
  }
}

// Gravity's generalized force on each free coordinate, through the couplers,
// against central differences of Simbody's gravitational potential energy
// with the dependents following.
TEST(StaticModel, GravitysForceIsMinusTheGradientOfThePotentialThroughTheCouplers) {
  const ModelFile leg =
      readModelFile(test::sourcePath("models/opensim/leg6dof9musc.osim"));
  ASSERT_FALSE(leg.model.couplers.empty());
  const SimbodyModel system(leg.model);
  const std::vector<double> q = at(leg.model, {{"hip_flexion_r", 0.4},
                                               {"knee_angle_r", -0.9},
                                               {"ankle_angle_r", 0.2},
                                               {"pelvis_tilt", 0.1}});
  const StaticModel statics(system, leg.muscles, q);
  const std::vector<double> zero(leg.muscles.size(), 0.0);
  const std::vector<double> with = statics.force(zero, true),
                            without = statics.force(zero, false);
  const auto energy = [&](const std::vector<double>& posture) {
    SimTK::State s = system.defaultState();
    system.setPosture(s, posture);
    system.system().realize(s, SimTK::Stage::Dynamics);
    return system.system().calcPotentialEnergy(s);
  };
  const double h = 1e-6;
  const std::vector<int> free = freeCoordinates(leg.model);
  ASSERT_EQ(free.size(), statics.free().size());
  for (std::size_t i = 0; i < free.size(); ++i) {
    std::vector<double> lo = q, hi = q;
    lo[static_cast<std::size_t>(free[i])] -= h;
    hi[static_cast<std::size_t>(free[i])] += h;
    const double expected = -(energy(hi) - energy(lo)) / (2 * h);
    EXPECT_NEAR(with[i] - without[i], expected, 1e-6 * (1 + std::fabs(expected)))
        << leg.model.coordinates[static_cast<std::size_t>(free[i])].name;
  }
}

TEST(ModelEquilibria, ArmTwentySixsPosturesBalanceEveryCoordinateAndHoldInSimulation) {
  const ModelFile arm26 = readModelFile(test::sourcePath("models/opensim/arm26.osim"));
  SearchOptions o;
  o.starts = 2;
  o.quiet = true;
  const std::vector<NamedPosture> postures{
      {{"r_shoulder_elev", 0}, {"r_elbow_flex", 30}},
      {{"r_shoulder_elev", 40}, {"r_elbow_flex", 80}}};
  const SearchReport r = findModelEquilibria(arm26.model, arm26.muscles, postures, o);
  EXPECT_TRUE(r.all_verified);
  ASSERT_EQ(r.eps.equilibria.size(), 2u);
  const SimbodyModel system(arm26.model);
  for (std::size_t k = 0; k < postures.size(); ++k) {
    const EquilibriumPoint& p = r.eps.equilibria[k];
    EXPECT_EQ(p.posture_deg, postures[k]);
    std::vector<double> stim;
    for (const ModelMuscle& m : arm26.model.muscles)
      stim.push_back(p.stimulation.at(m.name));
    const StaticModel statics(
        system, arm26.muscles,
        at(arm26.model,
           {{"r_shoulder_elev", postures[k].at("r_shoulder_elev") * kRadPerDeg},
            {"r_elbow_flex", postures[k].at("r_elbow_flex") * kRadPerDeg}}));
    for (double f : statics.force(stim, false)) EXPECT_LT(std::fabs(f), 1e-4);
    const std::vector<double> lambda = statics.fibreLengths(stim);
    for (std::size_t i = 0; i < lambda.size(); ++i)
      EXPECT_DOUBLE_EQ(p.lambda_m.at(arm26.model.muscles[i].name), lambda[i]);
    for (const auto& [name, value] : p.achieved_posture_deg)
      EXPECT_LT(std::fabs(value - postures[k].at(name)), o.eps_angle_deg) << name;
    EXPECT_GT(p.static_stiffness_N_m_per_rad, 0.0);
  }

  // The file of postures reads back whole, and only as a model's.
  const std::string path = test::tempPath("arm26_eps.json");
  writeEpsFile(r.eps, path);
  const EquilibriumSet back = readEpsFile(path, arm26.model);
  EXPECT_EQ(back.equilibria[1].posture_deg, postures[1]);
  EXPECT_EQ(back.equilibria[1].stimulation, r.eps.equilibria[1].stimulation);
  EXPECT_DOUBLE_EQ(back.eps_angle_deg, o.eps_angle_deg);
  const ArmModel female = readArmModel(test::sourcePath(test::kFemaleArm));
  EXPECT_TRUE(test::containsAll(test::inputErrorOf([&] { readEpsFile(path, female); }),
                                {"target_deg", "a read model's file of postures"}));
}

TEST(ModelEquilibria, BadPosturesAndSettingsAreInputErrorsNamingThem) {
  const ModelFile arm26 = readModelFile(test::sourcePath("models/opensim/arm26.osim"));
  const auto error = [&](const NamedPosture& p, SearchOptions o = {}) {
    o.quiet = true;
    return test::inputErrorOf([&] {
      findModelEquilibria(arm26.model, arm26.muscles, {p}, o, "postures.json");
    });
  };
  EXPECT_TRUE(
      test::containsAll(error({{"r_elbow_flex", 30}}),
                        {"postures.json: posture 0", "r_shoulder_elev", "no value"}));
  EXPECT_TRUE(test::containsAll(error({{"r_shoulder_elev", 0}, {"r_elbow_flex", 150}}),
                                {"r_elbow_flex", "150", "[0, 130"}));
  EXPECT_TRUE(test::containsAll(
      error({{"r_shoulder_elev", 0}, {"r_elbow_flex", 30}, {"wrist", 3}}),
      {"'wrist' is not a coordinate"}));
  SearchOptions hand;
  hand.disturbance = Disturbance::kHandForce;
  EXPECT_TRUE(
      test::containsAll(error({{"r_shoulder_elev", 0}, {"r_elbow_flex", 30}}, hand),
                        {"hand-force", "elbow's"}));
  SearchOptions fixed;
  fixed.fixed_groups = {{"DELT", 0.1}};
  EXPECT_TRUE(
      test::containsAll(error({{"r_shoulder_elev", 0}, {"r_elbow_flex", 30}}, fixed),
                        {"DELT", "not a muscle"}));
}

// Transfer between two read models of the same muscles: onto Arm26 itself
// the lambda targets stay and the postures hold from the first iteration;
// onto Arm26 with every muscle 30 % stronger the hybrid keeps each posture
// within 1.5 deg.
TEST(ModelTransfer, ArmTwentySixsEquilibriaTransferToAStrongerArmTwentySix) {
  const ModelFile arm26 = readModelFile(test::sourcePath("models/opensim/arm26.osim"));
  SearchOptions o;
  o.starts = 1;
  o.quiet = true;
  const EquilibriumSet eps =
      findModelEquilibria(arm26.model, arm26.muscles,
                          {{{"r_shoulder_elev", 0}, {"r_elbow_flex", 30}},
                           {{"r_shoulder_elev", 30}, {"r_elbow_flex", 70}}},
                          o)
          .eps;
  TransferSettings settings;
  const TransferResult same = transferEquilibria(arm26.model, arm26.muscles, eps,
                                                 arm26.model, arm26.muscles, settings);
  for (std::size_t e = 0; e < eps.equilibria.size(); ++e) {
    for (const auto& [name, lambda] : eps.equilibria[e].lambda_m)
      EXPECT_DOUBLE_EQ(same.eps.equilibria[e].lambda_m.at(name), lambda) << name;
    EXPECT_LT(same.angle_error_deg.front()[e], 0.1);
  }
  std::vector<MuscleParameters> stronger = arm26.muscles;
  for (MuscleParameters& m : stronger) m.F_max *= 1.3;
  const TransferResult r = transferEquilibria(arm26.model, arm26.muscles, eps,
                                              arm26.model, stronger, settings);
  ASSERT_EQ(r.angle_error_deg.size(), 3u);
  // At t1 the stronger arm is within 1.5 deg of every posture (measured 0.67
  // and 1.0 deg, still moving at up to 3 deg/s; its own stimulations open
  // loop drift 1.05 and 1.07 deg: Arm26's shoulder is soft, 11 N m/rad).
  for (std::size_t e = 0; e < eps.equilibria.size(); ++e)
    EXPECT_LT(r.angle_error_deg.back()[e], 1.5) << e;
  EXPECT_EQ(r.eps.criterion, "transfer");
  // A file that states no tolerances (written by hand) writes none back.
  EquilibriumSet unstated = r.eps;
  unstated.eps_angle_deg = unstated.eps_speed_deg_s = NAN;
  const std::string text = epsToJson(unstated).dump();
  EXPECT_EQ(text.find("null"), std::string::npos) << text;
  EXPECT_EQ(text.find("eps_angle_deg"), std::string::npos);
  ModelFile other = arm26;
  other.model.muscles[0].name = "DELT";
  EXPECT_TRUE(test::containsAll(test::inputErrorOf([&] {
                                  transferEquilibria(arm26.model, arm26.muscles, eps,
                                                     other.model, other.muscles,
                                                     settings);
                                }),
                                {"DELT", "no counterpart"}));
}

}  // namespace
}  // namespace ehtm

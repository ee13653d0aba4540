// lib/multibody/elbow_model: the elbow format as a multibody model. On both
// bundled arms, Simbody's general path over the converted model gives the
// elbow's own lengths and moment arms (arm/elbow_kinematics.h: the route the
// elbow's Simbody force, direct right-hand side and static solver share) at
// every angle of the range, wrapped or not (to 1e-14 m: they agree to
// rounding); and a run of the converted model
// moves as the elbow's own system does, under gravity and co-contraction and
// against the joint's stop (to 1e-6 deg at accuracy 1e-10: the two
// integrations differ by 2e-7 deg).

#include "multibody/elbow_model.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <nlohmann/json.hpp>

#include "arm/arm_system.h"
#include "arm/elbow_kinematics.h"
#include "common/units.h"
#include "multibody/model_path.h"
#include "multibody/model_protocol.h"
#include "multibody/model_run.h"
#include "muscle/activation_dynamics.h"
#include "test_support.h"

namespace ehtm {
namespace {

const char* const kArms[] = {"models/viva_female_arm.json",
                             "models/thums_v3_male_arm.json"};

TEST(ElbowModel, TheGeneralPathGivesTheElbowsLengthsAndMomentArms) {
  for (const char* file : kArms) {
    const ArmModel arm = readArmModel(test::sourcePath(file));
    const ElbowKinematics elbow(arm);
    const SimbodyModel model(multibodyModel(arm));
    int wrapped = 0;
    for (int i = 0; i < elbow.muscleCount(); ++i) {
      const ModelPath path(model, i);
      for (int k = 0; k <= 60; ++k) {
        const double q = arm.elbow.range_min_rad +
                         k * (arm.elbow.range_max_rad - arm.elbow.range_min_rad) / 60;
        SimTK::State s = model.defaultState();
        model.setCoordinate(s, 0, q);
        model.system().realize(s, SimTK::Stage::Position);
        const PathGeometry g = path.geometry(s);
        const PathKinematics expected = elbow.path(i, q);
        EXPECT_NEAR(g.length, expected.length_m, 1e-14) << file << " " << i << " " << q;
        EXPECT_NEAR(path.unitGeneralizedForces(s, g)[model.uIndex(s, 0)],
                    expected.moment_arm_m, 1e-14)
            << file << " " << i << " " << q;
        wrapped += g.length > (elbow.route(i).constant_length_m + 1e-9) &&
                   elbow.route(i).wrap.has_value();
      }
    }
    EXPECT_GT(wrapped, 0) << file << ": no wrapped path was compared";
  }
}

// The elbow's angle [deg] every 10 ms, by the elbow's system and by the
// converted model, at tight accuracy: they agree to the integrators' error.
// Returns the elbow's own angles.
std::vector<double> expectTheSameMotion(const ArmModel& arm, double start_deg,
                                        const std::vector<double>& stim) {
  const double duration = 0.6, dt = 0.01;
  IntegratorSettings tight;
  tight.accuracy = 1e-10;

  std::vector<PiecewiseLinear> curves;
  std::vector<double> activation;
  nlohmann::json per_muscle;
  for (std::size_t i = 0; i < stim.size(); ++i) {
    curves.push_back(PiecewiseLinear::constant(stim[i]));
    activation.push_back(
        steadyActivationState(arm.muscles[i].params.activation, stim[i]));
    per_muscle[arm.muscles[i].id] = stim[i];
  }
  const ArmSystem system(arm, ArmSystem::openLoop(curves));
  std::vector<double> own;
  system.run(system.initialState(start_deg * kRadPerDeg, activation), tight, duration, dt,
             [&](const SimTK::State& s) { own.push_back(system.angle(s) * kDegPerRad); });

  const MultibodyModel model = multibodyModel(arm);
  const ModelProtocol protocol = modelProtocolFromJson(
      {{"duration_s", duration},
       {"dt_out_s", dt},
       {"start_posture_deg", {{kElbowCoordinate, start_deg}}},
       {"initial_activation", "steady"},
       {"stimulation", per_muscle},
       {"integrator", {{"name", "dormand_prince"}, {"accuracy", 1e-10}}}},
      model, "test protocol");
  std::vector<double> general;
  runModel(model, muscleParameters(arm), protocol,
           [&](const std::vector<double>& row) { general.push_back(row[1]); });

  EXPECT_EQ(own.size(), general.size());
  if (own.size() != general.size()) return own;
  double moved = 0;
  for (std::size_t k = 0; k < own.size(); ++k) {
    EXPECT_NEAR(general[k], own[k], 1e-6) << arm.name << " at " << k * dt << " s";
    moved = std::max(moved, std::abs(own[k] - start_deg));
  }
  EXPECT_GT(moved, 1.0) << arm.name << ": the arm did not move";
  return own;
}

TEST(ElbowModel, ARunMovesAsTheElbowsOwnSystem) {
  for (const char* file : kArms) {
    const ArmModel arm = readArmModel(test::sourcePath(file));
    expectTheSameMotion(arm, 60, std::vector<double>(arm.muscles.size(), 0.3));
  }
}

TEST(ElbowModel, ARunAgainstTheJointsStopMovesAsTheElbowsOwnSystem) {
  const ArmModel arm = readArmModel(test::sourcePath(kArms[0]));
  std::vector<double> extensors;
  for (const ArmMuscle& m : arm.muscles)
    extensors.push_back(m.function == MuscleFunction::kExtensor ? 1.0 : 0.0);
  const double bottom_deg = arm.elbow.range_min_rad * kDegPerRad;
  const std::vector<double> own = expectTheSameMotion(arm, bottom_deg + 10, extensors);
  EXPECT_LT(*std::min_element(own.begin(), own.end()), bottom_deg)
      << "the stop was not reached";
}

}  // namespace
}  // namespace ehtm

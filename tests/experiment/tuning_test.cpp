#include "experiment/tuning.h"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>

#include "arm_fixtures.h"
#include "optimise/eps_file.h"

namespace ehtm {
namespace {

TuningParameter bounded(double start, double lower, double upper) {
  return {TuningParameter::Kind::kKp, "", -1, "x", start, lower, upper};
}

// The search core on analytic functions with known minima, for every
// algorithm: a shifted quadratic with its minimum inside the bounds, and one
// whose minimum lies outside them (the answer is on the bound).
TEST(Tuning, TheSearchFindsTheMinimaOfAnalyticFunctions) {
  const auto quadratic = [](const std::vector<double>& x) {
    return std::pow(x[0] - 1.2, 2) + 3 * std::pow(x[1] + 0.4, 2) +
           0.5 * std::pow(x[2] - 2.0, 2);
  };
  for (const auto& [name, algorithm] : tuningAlgorithmNames().items()) {
    TuningSettings s;
    s.algorithm = algorithm;
    s.max_evaluations = 2000;
    s.xtol_rel = 1e-8;
    const std::vector<TuningParameter> q{bounded(0, -3, 3), bounded(0, -3, 3),
                                         bounded(0, -3, 1.5)};
    const MinimiseResult r = minimiseBounded(quadratic, q, {0, 0, 0}, s);
    EXPECT_NEAR(r.x[0], 1.2, 1e-3) << name;
    EXPECT_NEAR(r.x[1], -0.4, 1e-3) << name;
    EXPECT_NEAR(r.x[2], 1.5, 1e-3) << name;  // the upper bound
    EXPECT_NEAR(r.value, 0.125, 1e-5) << name;
    EXPECT_LE(r.evaluations, s.max_evaluations) << name;
  }
}

// A study on the frozen two-muscle arm (BRAC, TRLA) between its equilibria
// at 60 and 90 deg, optimised into a fresh temporary folder (the tuner's
// cache). With the fixture's equilibria written there and no cache key, the
// tuner optimised its own on a fresh machine and missed the references.
struct SmallStudy {
  ArmModel model = test::twoMuscleArm();
  EquilibriumSet eps;  ///< the source arm's, as the tuner finds them in dir
  KistemakerProtocol protocol;
  std::string dir;

  explicit SmallStudy(const std::string& name) {
    protocol.start_angle_deg = 60;
    protocol.target_angles_deg = {90};
    protocol.switch_times_s = {0.1};
    protocol.end_time_s = 0.5;
    protocol.lambda_shift_duration_s = 0.25;
    protocol.source_arm.label = "small_a";
    protocol.target_arm.label = "small_b";
    protocol.tuning.per_group_gains = false;
    dir = test::tempPath(name);
    std::filesystem::remove_all(dir);  // no cache of an earlier run
    std::filesystem::create_directories(dir);
    // Optimised and cached in dir, so that the references made from them
    // and the tuner's runs start from the same equilibria.
    KistemakerStudyOptions o;
    o.out_dir = dir;
    eps = kistemakerSourceEquilibria(protocol, model, o);
  }
  Signal angleOf(const ControllerRow& row) const {
    return runKistemaker(model, eps, row, protocol, {}).angle_deg;
  }
};

// A problem with a known optimum: the reference is the arm's own movement
// under the lambda controller with kp 5, kd 0.4 s and a 0.15 s shift, so
// the MSE is exactly 0 there; tuned from umat41's 3, 1 s and 0.25 s, the
// tuner finds that movement again (MSE under 1e-3 deg^2) and its gains.
TEST(Tuning, RecoversTheParametersThatMadeTheReference) {
  SmallStudy study("tuning_known_optimum");
  ControllerRow truth(ControllerType::kLambda);
  truth.kp = 5.0;
  truth.kd_s = 0.4;
  truth.lambda_shift_duration_s = 0.15;
  study.protocol.controllers = {ControllerType::kLambda};
  study.protocol.tuning.max_evaluations = 1000;  // it stops on xtol_rel first
  study.protocol.tuning.xtol_rel = 1e-6;
  TuningOptions o;
  o.study.out_dir = study.dir;
  o.study.reference = study.angleOf(truth);
  o.study.reference_name = "the movement with kp 5";
  const TuningResult r = tuneKistemaker(study.protocol, study.model, study.model, o);
  ASSERT_EQ(r.rows.size(), 1u);
  const TunedRow& row = r.rows[0];
  EXPECT_GT(row.source_before.mse_deg2, 1.0);
  EXPECT_LT(row.source_after.mse_deg2, 1e-3);
  EXPECT_NEAR(row.after.kp, 5.0, 0.01);
  EXPECT_NEAR(row.after.kd_s, 0.4, 0.002);
  EXPECT_NEAR(row.after.lambda_shift_duration_s, 0.15, 0.001);
  // The tuned protocol is written and reads back with the tuned row.
  const KistemakerProtocol back =
      readKistemakerProtocol(study.dir + "/tuned_protocol.json");
  EXPECT_EQ(back.controllers[0], row.after);
  EXPECT_TRUE(std::filesystem::exists(study.dir + "/tuning.md"));
}

// Rows and starts are independent seeded searches: one thread or two, the
// same tuned rows bit for bit.
TEST(Tuning, TheResultDoesNotDependOnTheThreads) {
  SmallStudy study("tuning_threads");
  ControllerRow intermittent(ControllerType::kHybridKistemaker);
  intermittent.command = CommandForm::kIntermittent;
  intermittent.intermittent = {{1.5}, {0.05}};
  study.protocol.controllers = {ControllerType::kLambda, intermittent};
  study.protocol.tuning.max_evaluations = 20;
  study.protocol.tuning.starts = 2;
  TuningOptions o;
  o.study.out_dir = study.dir;
  o.study.threads = 1;
  const TuningResult one = tuneKistemaker(study.protocol, study.model, study.model, o);
  o.study.threads = 2;
  const TuningResult two = tuneKistemaker(study.protocol, study.model, study.model, o);
  ASSERT_EQ(one.rows.size(), 2u);
  for (std::size_t i = 0; i < one.rows.size(); ++i) {
    EXPECT_EQ(one.rows[i].found, two.rows[i].found);
    EXPECT_EQ(one.rows[i].source_after.mse_deg2, two.rows[i].source_after.mse_deg2);
    EXPECT_LE(one.rows[i].source_after.mse_deg2, one.rows[i].source_before.mse_deg2);
    EXPECT_EQ(one.rows[i].evaluations, 2 * 20);
  }
}

// Bad settings are input errors naming the field, before any simulation.
TEST(Tuning, BadSettingsNameTheField) {
  const std::string head = R"({"start_angle_deg": 60, "target_angles_deg": [90],
      "switch_times_s": [0.1], "end_time_s": 0.8, "source_arm": {"label": "a"},
      "target_arm": {"label": "b"}, )";
  const std::vector<std::pair<std::string, std::string>> file_cases{
      {R"("tuning": {"budget": 3})", "budget"},
      {R"("tuning": {"kp_bounds": [5, 1]})", "kp_bounds"},
      {R"("tuning": {"kp_bounds": [1]})", "kp_bounds"},
      {R"("tuning": {"hold_bounds_s": [-1, 0.2]})", "hold_bounds_s"},
      {R"("tuning": {"algorithm": "cmaes"})", "algorithm"},
      {R"("tuning": {"max_evaluations": 0})", "max_evaluations"}};
  const std::string path = test::tempPath("tuning_bad.json");
  for (const auto& [block, field] : file_cases) {
    std::ofstream(path) << head << block << "}";
    const std::string what = test::inputErrorOf([&] { readKistemakerProtocol(path); });
    EXPECT_NE(what.find(path), std::string::npos) << block << ": " << what;
    EXPECT_NE(what.find(field), std::string::npos) << block << ": " << what;
  }
  // Bounds that exclude the start, and rows that do not exist or have
  // nothing to tune: named before any simulation (no cache in the folder).
  SmallStudy study("tuning_bad_start");
  std::filesystem::remove_all(study.dir);
  study.protocol.controllers = {ControllerType::kAlpha, ControllerType::kLambda};
  const auto errorOf = [&](const KistemakerProtocol& p) {
    TuningOptions o;
    o.study.out_dir = study.dir;
    return test::inputErrorOf([&] { tuneKistemaker(p, study.model, study.model, o); });
  };
  KistemakerProtocol p = study.protocol;
  p.tuning.kp_bounds = {4, 10};  // the start is the protocol's kp, 3
  EXPECT_NE(errorOf(p).find("tuning.kp_bounds"), std::string::npos) << errorOf(p);
  p = study.protocol;
  p.tuning.rows = {"alpha"};
  EXPECT_NE(errorOf(p).find("nothing to tune"), std::string::npos) << errorOf(p);
  p.tuning.rows = {"hybrid"};
  EXPECT_NE(errorOf(p).find("tuning.rows"), std::string::npos) << errorOf(p);
  EXPECT_FALSE(std::filesystem::exists(study.dir));  // nothing ran, nothing written
}

}  // namespace
}  // namespace ehtm

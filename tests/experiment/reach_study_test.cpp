// lib/experiment/reach_protocol and reach_study on Arm26: the reference's
// peak speeds are the minimum-jerk closed form; lambda control with the
// bundled protocol's stiff gains reaches every posture within 2 deg and
// holds it, and the Kistemaker hybrid within half a degree; the scores do
// not depend on the thread count; bad protocols name the field.

#include <gtest/gtest.h>

#include <cmath>
#include <nlohmann/json.hpp>

#include "common/field_table.h"
#include "experiment/reach_study.h"
#include "test_support.h"

namespace ehtm {
namespace {

using nlohmann::json;

const char* kReach = "experiments/arm26/reach.json";

ReachProtocol bundled(const std::vector<std::string>& rows) {
  json j = readJsonFile(test::sourcePath(kReach));
  json keep = json::array();
  for (const json& row : j["controllers"]) {
    const std::string label =
        row.is_string() ? row.get<std::string>() : row.value("name", std::string());
    if (std::find(rows.begin(), rows.end(), label) != rows.end()) keep.push_back(row);
  }
  j["controllers"] = keep;
  return reachProtocolFromJson(j, kReach);
}

ModelFile arm26() {
  return readModelFile(test::sourcePath("models/opensim/arm26.osim"));
}

TEST(ReachStudy, LambdaReachesEveryPostureOfArmTwentySixWithinTwoDegreesAndHoldsIt) {
  const ReachProtocol p = bundled({"lambda_stiff", "hybrid_kistemaker"});
  ASSERT_EQ(p.controllers.size(), 2u);
  ReachOptions o;
  o.quiet = true;
  const ReachResult r = runReachStudy(arm26(), p, o);
  ASSERT_EQ(r.coordinates, (std::vector<std::string>{"r_shoulder_elev", "r_elbow_flex"}));
  for (const ReachRowResult& row : r.rows) {
    const double bound = row.row.label() == "lambda_stiff" ? 2.0 : 0.5;
    for (std::size_t k = 0; k < p.switch_times_s.size(); ++k) {
      EXPECT_LT(row.score.hold_error_deg[k], bound) << row.row.label() << " step " << k;
      EXPECT_TRUE(std::isfinite(row.score.settling_time_s[k]))
          << row.row.label() << " step " << k;
    }
    // The hold error is each coordinate's distance from its target at the end.
    for (std::size_t i = 0; i < r.coordinates.size(); ++i) {
      const double end = row.coordinate_deg[i].value.back();
      EXPECT_LE(std::fabs(end - p.postures.back().at(r.coordinates[i])),
                row.score.hold_error_deg.back() + 1e-12);
    }
  }
  // The reference's peak speed is the minimum-jerk 1.875 |x1 - x0| / D.
  for (std::size_t i = 0; i < r.coordinates.size(); ++i)
    for (std::size_t k = 0; k < p.switch_times_s.size(); ++k) {
      const double dx =
          p.postures[k + 1].at(r.coordinates[i]) - p.postures[k].at(r.coordinates[i]);
      EXPECT_NEAR(r.reference_peak_speed_deg_s[i][k],
                  1.875 * std::fabs(dx) / p.movement_duration_s, 1e-9);
    }
}

TEST(ReachStudy, ScoresDoNotDependOnTheThreadCount) {
  ReachProtocol p = bundled({"hybrid_standard", "lambda"});
  p.end_time_s = 1.0;
  p.switch_times_s = {0.0, 0.5};
  p.movement_duration_s = 0.3;
  const ModelFile model = arm26();
  ReachOptions one, two;
  one.quiet = two.quiet = true;
  one.threads = 1;
  const ReachResult a = runReachStudy(model, p, one), b = runReachStudy(model, p, two);
  for (std::size_t k = 0; k < a.rows.size(); ++k) {
    const std::vector<double> x = reachValues(a, a.rows[k].score),
                              y = reachValues(b, b.rows[k].score);
    ASSERT_EQ(x.size(), y.size());
    for (std::size_t i = 0; i < x.size(); ++i)  // NaN: never settled, in both
      EXPECT_TRUE(x[i] == y[i] || (std::isnan(x[i]) && std::isnan(y[i]))) << i;
    EXPECT_EQ(a.rows[k].coordinate_deg[1].value, b.rows[k].coordinate_deg[1].value);
  }
}

TEST(ReachProtocol, BadFieldsAreInputErrorsNamingThem) {
  const json base = readJsonFile(test::sourcePath(kReach));
  const auto error = [&](const char* patch) {
    json j = base;
    j.merge_patch(json::parse(patch));
    return test::inputErrorOf([&] { reachProtocolFromJson(j, "reach.json"); });
  };
  EXPECT_TRUE(test::containsAll(error(R"({"switch_times_s": [0]})"),
                                {"reach.json", "switch_times_s", "one per posture"}));
  EXPECT_TRUE(test::containsAll(error(R"({"switch_times_s": [0, 7]})"),
                                {"switch_times_s[1]", "before end_time_s"}));
  EXPECT_TRUE(test::containsAll(error(R"({"movement_duration_s": 4})"),
                                {"movement_duration_s", "before the next switch"}));
  EXPECT_TRUE(test::containsAll(error(R"({"postures": [{"r_elbow_flex": 30}]})"),
                                {"postures", "2 to"}));
  EXPECT_TRUE(test::containsAll(error(R"({"delay_s": 1e-6})"), {"delay_s"}));
  EXPECT_TRUE(test::containsAll(error(R"({"controllers": ["reflex"]})"), {"reflex"}));
  // A posture the model refuses, when the study starts.
  json j = base;
  j["postures"][1]["r_elbow_flex"] = 140;
  const ReachProtocol p = reachProtocolFromJson(j, "reach.json");
  ReachOptions o;
  o.quiet = true;
  EXPECT_TRUE(test::containsAll(test::inputErrorOf([&] { runReachStudy(arm26(), p, o); }),
                                {"postures[1]", "r_elbow_flex", "140"}));
}

}  // namespace
}  // namespace ehtm

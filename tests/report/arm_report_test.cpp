// Arm runs as a report document (report/arm_report.h): one line per run in
// every plot, thinned to the limit and keeping the last row; one animation
// frame per frame step, each drawn at the run's own angle; and the page
// (report/report_page.h) holds the document intact, unable to end its script.

#include "report/arm_report.h"

#include <gtest/gtest.h>

#include <cmath>

#include "arm/arm_figure.h"
#include "arm/eigen_vec3.h"
#include "arm_fixtures.h"
#include "common/input_error.h"
#include "common/units.h"
#include "report/report_page.h"

namespace ehtm {
namespace {

// 2 s at 1 ms of a forearm swinging 30 -> 90 deg, muscle signals made up.
TimeSeries swing(const ArmModel& m) {
  TimeSeries s{{"t", "angle_deg", "omega_deg_s"}, {}};
  for (const ArmMuscle& mu : m.muscles) {
    for (const char* c : {"_stim", "_q", "_F_MTU"}) s.columns.push_back(mu.id + c);
  }
  for (int i = 0; i <= 2000; ++i) {
    const double t = i * 1e-3;
    std::vector<double> r{t, 30 + 60 * t / 2, 30};
    for (std::size_t k = 0; k < m.muscles.size(); ++k) {
      r.insert(r.end(), {0.5, 0.4, 100.0 * (k + 1) * t});
    }
    s.rows.push_back(r);
  }
  return s;
}

TEST(ArmReport, PlotsHoldEveryRunThinnedAndFramesFollowTheAngle) {
  const ArmModel model = test::twoMuscleArm();
  const TimeSeries a = swing(model), b = swing(model);
  const nlohmann::json doc =
      armRunsReport({{"a", &model, &a}, {"b", &model, &b}},
                    ReportReference{"ref", {0, 2}, {30, 90}}, ReportSettings{0.05, 400});
  const nlohmann::json& rows = doc["series"]["rows"];
  ASSERT_EQ(rows.size(), 2u);
  EXPECT_EQ(rows[0]["name"], "a");
  // 2001 rows, every 6th kept (ceil(2001 / 400)), and the last.
  ASSERT_EQ(rows[0]["t_s"].size(), 335u);
  EXPECT_EQ(rows[0]["t_s"].back(), 2.0);
  EXPECT_EQ(rows[0]["columns"]["angle_deg"].back(), 90.0);
  EXPECT_EQ(doc["series"]["plots"].size(), 5u);
  EXPECT_EQ(doc["series"]["reference"]["name"], "ref");

  const nlohmann::json& anim = doc["animation"];
  ASSERT_EQ(anim["t_s"].size(), 41u);          // 0, 0.05, ..., 2
  EXPECT_EQ(anim["colour"][2]["max"], 400.0);  // the second muscle's 200 N/s for 2 s
  const nlohmann::json& frame = anim["panels"][1]["frames"][30];  // t = 1.5 s, 75 deg
  const ArmFigure f = armFigure(model, 75 * kRadPerDeg);
  const Eigen::Vector3d elbow = toEigen(model.elbow.location_m);
  const Eigen::Vector3d tip = f.bodies[1].points.back() - elbow;
  for (int k = 0; k < 3; ++k)
    EXPECT_NEAR(frame["b"][1][3 + k].get<double>(), tip[k] * 1e3, 0.05);
  EXPECT_EQ(frame["force"][1], 300.0);
  EXPECT_GE(anim["panels"][0]["radius_mm"].get<double>(), tip.norm() * 1e3);
}

TEST(ArmReport, TooManyFramesAndRunsWithoutAnAngleAreInputErrors) {
  const ArmModel model = test::twoMuscleArm();
  const TimeSeries a = swing(model);
  EXPECT_THROW(
      armRunsReport({{"a", &model, &a}}, std::nullopt, ReportSettings{1e-6, 400}),
      InputError);
  TimeSeries no_angle{{"t", "omega_deg_s"}, {{0, 1}}};
  EXPECT_THROW(armRunsReport({{"b", &model, &no_angle}}, std::nullopt), InputError);
}

TEST(ReportPage, HoldsTheDocumentWhichCannotEndItsScript) {
  const nlohmann::json doc{{"title", "</script><script>alert(1)</script>"}};
  const std::string page = reportPageHtml(doc);
  const std::string open = "<script type=\"application/json\" id=\"ehtm-data\">";
  const std::size_t begin = page.find(open) + open.size();
  const std::size_t end = page.find("</script>", begin);
  const std::string data = page.substr(begin, end - begin);
  EXPECT_EQ(nlohmann::json::parse(data), doc);           // "<\/" is "</" in JSON
  EXPECT_NE(page.find("plotly.js"), std::string::npos);  // the library inlined
  EXPECT_EQ(page.find("/*EHTM-"), std::string::npos);    // every marker replaced
}

}  // namespace
}  // namespace ehtm

// lib/multibody/model_run, model_protocol and model_geometry on Arm26 and
// the leg: the protocol's bad inputs name the field; a co-contraction run
// comes to rest, and its l_MTU columns are the geometry table's at the same
// posture; the geometry's moment arms are -dl/dq of its own lengths (central
// differences over neighbouring postures); the coordinates each muscle
// crosses follow from the bodies its path touches.

#include <gtest/gtest.h>

#include <cmath>
#include <nlohmann/json.hpp>

#include "common/input_error.h"
#include "model/model_muscles.h"
#include "model/osim_reader.h"
#include "multibody/model_geometry.h"
#include "multibody/model_protocol.h"
#include "multibody/model_run.h"
#include "test_support.h"

namespace ehtm {
namespace {

using nlohmann::json;

MultibodyModel arm26() {
  return readOsim(test::sourcePath("models/opensim/arm26.osim")).model;
}

void expectInputError(const json& j, const MultibodyModel& model,
                      const std::vector<std::string>& parts) {
  try {
    modelProtocolFromJson(j, model, "p.json");
    ADD_FAILURE() << "no error for " << j.dump();
  } catch (const InputError& e) {
    for (const std::string& part : parts)
      EXPECT_NE(std::string(e.what()).find(part), std::string::npos) << e.what();
  }
}

TEST(ModelProtocol, ReadsThePostureInDegreesAndEachMusclesStimulation) {
  const MultibodyModel m = arm26();
  const ModelProtocol p = modelProtocolFromJson(
      json::parse(R"({"duration_s": 1, "start_posture_deg": {"r_elbow_flex": 90},
                      "stimulation": {"all": 0.2, "BRA": 0.5},
                      "loads": [{"coordinate": "r_shoulder_elev", "schedule": 1.5}]})"),
      m, "p.json");
  EXPECT_DOUBLE_EQ(
      p.start_posture[static_cast<std::size_t>(m.coordinateIndex("r_elbow_flex"))],
      M_PI / 2);
  EXPECT_DOUBLE_EQ(
      p.start_posture[static_cast<std::size_t>(m.coordinateIndex("r_shoulder_elev"))],
      0.0);
  EXPECT_DOUBLE_EQ(p.controllers[0].stim_open.value(0.3), 0.2);  // TRIlong: all
  EXPECT_DOUBLE_EQ(p.controllers[5].stim_open.value(0.3), 0.5);  // BRA: its own
  ASSERT_EQ(p.loads.size(), 1u);
  EXPECT_EQ(p.loads[0].coordinate, m.coordinateIndex("r_shoulder_elev"));
}

TEST(ModelProtocol, BadFieldsAreInputErrorsNamingThem) {
  const MultibodyModel m = arm26();
  expectInputError(json::parse(R"({"duration_s": 1, "start_posture_deg": {"knee": 3}})"),
                   m, {"p.json", "start_posture_deg", "knee", "not a coordinate"});
  expectInputError(
      json::parse(R"({"duration_s": 1, "start_posture_deg": {"r_elbow_flex": 140}})"), m,
      {"start_posture_deg.r_elbow_flex", "140", "[0, 130"});
  expectInputError(json::parse(R"({"duration_s": 1, "stimulation": {"BIC": 0.1}})"), m,
                   {"stimulation", "BIC", "not a muscle"});
  expectInputError(json::parse(R"({"duration_s": 1, "stimulation": {"BRA": 1.5}})"), m,
                   {"stimulation.BRA", "1.5", "[0, 1]"});
  expectInputError(json::parse(R"({"duration_s": 1, "stimulation": {"BRA": 0.1},
                                   "controllers": {"BRA": {"type": "alpha"}}})"),
                   m, {"controllers.BRA", "both"});
  expectInputError(json::parse(R"({"duration_s": 1, "loads": [{"coordinate": "hip"}]})"),
                   m, {"loads[0]"});
  expectInputError(json::parse(R"({"duration_s": -1})"), m, {"duration_s", "-1"});
  expectInputError(json::parse(R"({"duration_s": 1, "stimulation": {"all": 0.1},
                                   "controllers": {"all": {"type": "alpha"}}})"),
                   m, {"stimulation", "controllers", "all"});
  // The leg's patella follows the knee through a coupler.
  const MultibodyModel leg =
      readOsim(test::sourcePath("models/opensim/leg6dof9musc.osim")).model;
  ASSERT_FALSE(leg.couplers.empty());
  const std::string follower =
      leg.coordinates[static_cast<std::size_t>(leg.couplers[0].dependent)].name;
  expectInputError(json{{"duration_s", 1}, {"start_posture_deg", {{follower, 1.0}}}}, leg,
                   {follower, "coupler", "set that one instead"});
}

TEST(ModelRun, Arm26UnderCoContractionComesToRestWithTheGeometrysLengths) {
  const MultibodyModel m = arm26();
  const ModelProtocol p = modelProtocolFromJson(
      json::parse(R"({"duration_s": 3, "dt_out_s": 0.01, "initial_activation": "steady",
                      "start_posture_deg": {"r_elbow_flex": 90}, "stimulation": {"all": 0.3}})"),
      m, "p.json");
  std::vector<std::vector<double>> rows;
  const SimulationStats stats =
      runModel(m, ehtmMuscles(m, json(), "none"), p,
               [&](const std::vector<double>& r) { rows.push_back(r); });
  ASSERT_FALSE(stats.failed) << stats.failure;
  const std::vector<std::string> cols = modelRunColumns(m);
  ASSERT_EQ(rows.size(), 301u);
  ASSERT_EQ(rows.back().size(), cols.size());
  EXPECT_EQ(cols[1], "r_shoulder_elev_deg");
  EXPECT_EQ(cols[4], "r_elbow_flex_deg_s");
  const std::vector<double>& end = rows.back();
  EXPECT_LT(std::fabs(end[2]), 1e-2);  // at rest [deg/s]
  EXPECT_LT(std::fabs(end[4]), 1e-2);
  EXPECT_GT(std::fabs(end[3] - 90.0), 1.0);  // and somewhere else than it started
  // The run's l_MTU columns against the geometry table at its end posture.
  const GeometryTable g = modelGeometry(m, {{end[1] * M_PI / 180, end[3] * M_PI / 180}});
  for (const ModelMuscle& muscle : m.muscles) {
    const auto run_col = std::find(cols.begin(), cols.end(), muscle.name + "_l_MTU");
    const auto geo_col =
        std::find(g.columns.begin(), g.columns.end(), muscle.name + "_l_MTU_m");
    ASSERT_TRUE(run_col != cols.end() && geo_col != g.columns.end()) << muscle.name;
    EXPECT_NEAR(end[static_cast<std::size_t>(run_col - cols.begin())],
                g.rows[0][static_cast<std::size_t>(geo_col - g.columns.begin())], 1e-9)
        << muscle.name;
  }
}

TEST(ModelRun, TheRosenbrockWMethodOnArm26AgreesWithATightExplicitRun) {
  // The model gives the W-method its Jacobian's groups and the muscles'
  // tension gains; whatever the matrix, the method's order holds, so a run
  // at its accuracy stays close to a tight dormand_prince run.
  const MultibodyModel m = arm26();
  const std::vector<MuscleParameters> muscles = ehtmMuscles(m, json(), "none");
  const auto endOf = [&](const char* integrator, double accuracy) {
    json j =
        json::parse(R"({"duration_s": 1, "dt_out_s": 0.01, "initial_activation": "steady",
                             "start_posture_deg": {"r_elbow_flex": 90}, "stimulation": {"all": 0.3}})");
    j["integrator"] = {{"name", integrator}, {"accuracy", accuracy}};
    std::vector<double> last;
    const SimulationStats stats =
        runModel(m, muscles, modelProtocolFromJson(j, m, "p.json"),
                 [&](const std::vector<double>& r) { last = r; });
    EXPECT_FALSE(stats.failed) << stats.failure;
    return last;
  };
  const std::vector<double> w = endOf("rosenbrock_w", 1e-5),
                            tight = endOf("dormand_prince", 1e-10);
  EXPECT_NEAR(w[1], tight[1], 2e-3);           // r_shoulder_elev_deg
  EXPECT_NEAR(w[3], tight[3], 2e-3);           // r_elbow_flex_deg
  EXPECT_GT(std::fabs(tight[3] - 90.0), 1.0);  // it moved
}

TEST(ModelGeometry, EachMomentArmIsMinusTheSlopeOfItsLength) {
  for (const char* file :
       {"models/opensim/arm26.osim", "models/opensim/leg6dof9musc.osim"}) {
    SCOPED_TRACE(file);
    const MultibodyModel m = readOsim(test::sourcePath(file)).model;
    const std::vector<std::vector<int>> crossed = crossedCoordinates(m);
    std::vector<double> q0;
    for (const Coordinate& c : m.coordinates)
      q0.push_back(c.locked ? c.default_value
                            : c.range_min + 0.55 * (c.range_max - c.range_min));
    const double h = 1e-6;
    std::vector<std::vector<double>> postures{q0};
    for (std::size_t c = 0; c < q0.size(); ++c)
      for (double sign : {1.0, -1.0}) {
        std::vector<double> q = q0;
        q[c] += sign * h;
        postures.push_back(q);
      }
    const GeometryTable g = modelGeometry(m, postures);
    std::size_t col = q0.size();
    for (std::size_t i = 0; i < m.muscles.size(); ++i) {
      const std::size_t l_col = col++;
      EXPECT_EQ(g.columns[l_col], m.muscles[i].name + "_l_MTU_m");
      EXPECT_FALSE(crossed[i].empty()) << m.muscles[i].name;
      for (int c : crossed[i]) {
        const std::size_t k = static_cast<std::size_t>(c);
        const double dl_dq =
            (g.rows[1 + 2 * k][l_col] - g.rows[2 + 2 * k][l_col]) / (2 * h);
        // TRIlong's two wraps next to each other: docs/opensim.md (0.65 mm).
        const double tol = m.muscles[i].name == "TRIlong" ? 1e-3 : 1e-8;
        EXPECT_NEAR(g.rows[0][col++], -dl_dq, tol) << g.columns[col - 1];
      }
    }
    EXPECT_EQ(col, g.columns.size());
  }
}

TEST(ModelGeometry, AMuscleCrossesTheJointsBetweenTheBodiesOfItsPath) {
  const MultibodyModel m = arm26();
  const std::vector<std::vector<int>> crossed = crossedCoordinates(m);
  const int shoulder = m.coordinateIndex("r_shoulder_elev"),
            elbow = m.coordinateIndex("r_elbow_flex");
  for (std::size_t i = 0; i < m.muscles.size(); ++i) {
    const std::string& n = m.muscles[i].name;
    // The long heads run from the scapula (ground) to the forearm.
    const std::vector<int> expected = n == "TRIlong" || n == "BIClong" || n == "BICshort"
                                          ? std::vector<int>{shoulder, elbow}
                                          : std::vector<int>{elbow};
    std::vector<int> sorted = expected;
    std::sort(sorted.begin(), sorted.end());
    EXPECT_EQ(crossed[i], sorted) << n;
  }
}

}  // namespace
}  // namespace ehtm

#include "arm/arm_model.h"

#include <gtest/gtest.h>

#include "arm_fixtures.h"

#include <cmath>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>

#include "arm/arm_protocol.h"
#include "arm/arm_system.h"
#include "common/field_table.h"
#include "common/input_error.h"
#include "common/piecewise_linear.h"
#include "muscle/muscle_file.h"

namespace ehtm {
namespace {

const std::string kModel = test::sourcePath(test::kFemaleArm);

std::string modelErrorOf(nlohmann::json j) {
  const std::string path = ::testing::TempDir() + "/bad_arm.json";
  std::ofstream(path) << j.dump();
  try {
    readArmModel(path);
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

TEST(ArmModel, BundledModelsRead) {
  const ArmModel m = readArmModel(kModel);
  ASSERT_EQ(m.muscles.size(), 9u);
  EXPECT_EQ(m.muscles[0].id, "BILH");
  EXPECT_DOUBLE_EQ(m.muscles[0].params.F_max, 283.0);      // Table 5, 0.283 kN
  EXPECT_DOUBLE_EQ(m.muscles[0].params.l_CEopt, 0.10918);  // 109.18 mm
  EXPECT_EQ(m.groupMembers("BEF").size(), 2u);
  EXPECT_EQ(m.groups().size(), 6u);  // BEF, BRAC, BRAD, TRLO, MEE, MEF
  const ArmModel male = test::maleArm();
  EXPECT_DOUBLE_EQ(male.muscles[2].params.F_max, 987.0);  // Table 6 BRAC
}

TEST(ArmModel, BadInputNamesTheFileAndField) {
  const nlohmann::json good = readJsonFile(kModel);
  nlohmann::json j = good;
  j["muscles"][3]["path"][0]["body"] = "hand";
  std::string e = modelErrorOf(j);
  EXPECT_NE(e.find("bad_arm.json: muscles[3] (BRAD): path[0]: field 'body' = \"hand\""),
            std::string::npos)
      << e;

  j = good;
  j["muscles"][1]["path"] = nlohmann::json::array({j["muscles"][1]["path"][0]});
  e = modelErrorOf(j);
  EXPECT_NE(
      e.find("muscles[1] (BISH): field 'path' must be an array of at least 2 objects"),
      std::string::npos)
      << e;

  j = good;
  j["forearm"]["inertia_about_com_kg_m2"] = {{0.01, 0, 0}, {0, -0.001, 0}, {0, 0, 0.01}};
  e = modelErrorOf(j);
  EXPECT_NE(e.find("forearm: field 'inertia_about_com_kg_m2' is not positive definite"),
            std::string::npos)
      << e;

  j = good;
  j["muscles"][0]["params"]["F_max"] = -1;
  e = modelErrorOf(j);
  EXPECT_NE(e.find("muscles[0] (BILH): params: field 'F_max' = -1"), std::string::npos)
      << e;

  j = good;
  j["forearm"]["mass"] = 1.0;
  EXPECT_NE(modelErrorOf(j).find("forearm: unknown field 'mass'"), std::string::npos);
}

std::string protocolErrorOf(const nlohmann::json& j) {
  try {
    armProtocolFromJson(j, readArmModel(kModel), "p.json");
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

// A path may cross the elbow at most kMaxElbowCrossings times: the path's
// geometry holds a fixed number of body forces (no allocation per
// realization), and a file with more is rejected at load, by name.
TEST(ArmModel, APathThatCrossesTheElbowTooOftenIsRejectedAtLoad) {
  nlohmann::json j = readJsonFile(test::dataPath("two_muscle_arm.json"));
  nlohmann::json& path = j["muscles"][0]["path"];
  const nlohmann::json up = path[0], down = path.back();
  path = nlohmann::json::array();
  for (int k = 0; k <= kMaxElbowCrossings; ++k) {
    path.push_back(up);
    path.push_back(down);
  }
  const std::string e = test::inputErrorOf([&] { armModelFromJson(j, "crossing.json"); });
  EXPECT_TRUE(test::containsAll(e, {"crossing.json", "muscles[0] (BRAC)", "'path'",
                                    "crosses the elbow 9 times", "at most 4"}));
  // At the limit it reads, and the arm builds and runs.
  path = nlohmann::json::array({up, down, up, down, up});  // 4 crossings: the limit
  const ArmModel m = armModelFromJson(j, "crossing.json");
  const ArmSystem arm(m, ArmSystem::openLoop({PiecewiseLinear::constant(0.0),
                                              PiecewiseLinear::constant(0.0)}));
  SimTK::State s = arm.initialState(M_PI / 2);
  arm.system().realize(s, SimTK::Stage::Dynamics);
  EXPECT_TRUE(std::isfinite(arm.muscleTorque(s)));
}

TEST(ArmProtocol, BadInputNamesTheField) {
  const nlohmann::json good = {{"start_angle_deg", 90}, {"duration_s", 1.0}};
  EXPECT_EQ(protocolErrorOf(good), "");
  nlohmann::json j = good;
  j["start_angle_deg"] = 170;
  EXPECT_NE(protocolErrorOf(j).find("p.json: field 'start_angle_deg' = 170 is outside "
                                    "the allowed range [0, 150] deg"),
            std::string::npos)
      << protocolErrorOf(j);
  j = good;
  j["stimulation"] = {{"BILH", 1.2}};
  EXPECT_NE(protocolErrorOf(j).find(
                "p.json: stimulation.BILH: field 'stimulation' = 1.2 is outside the "
                "allowed range [0, 1]"),
            std::string::npos)
      << protocolErrorOf(j);
  j = good;
  j["stimulation"] = {{"DELT", 0.1}};
  EXPECT_NE(
      protocolErrorOf(j).find("names \"DELT\", which is neither a muscle id nor a group"),
      std::string::npos);
  j = good;
  j["integrator"] = {{"name", "leapfrog"}};
  EXPECT_NE(protocolErrorOf(j).find("\"leapfrog\" is not one of"), std::string::npos);
}

TEST(ArmProtocol, GroupsAndIdsSetStimulation) {
  const ArmModel model = readArmModel(kModel);
  const ArmProtocol p =
      armProtocolFromJson({{"start_angle_deg", 90},
                           {"duration_s", 1.0},
                           {"stimulation", {{"BEF", 0.2}, {"BISH", 0.3}}}},
                          model, "p.json");
  EXPECT_DOUBLE_EQ(p.setup.controllers[0].stim_open.value(0.5),
                   0.2);  // BILH from its group
  EXPECT_DOUBLE_EQ(p.setup.controllers[1].stim_open.value(0.5),
                   0.3);  // BISH by id overrides
  EXPECT_DOUBLE_EQ(p.setup.controllers[2].stim_open.value(0.5), 0.0);  // BRAC not named
}

}  // namespace
}  // namespace ehtm

// The `ehtm` program run as a user runs it.

#include <gtest/gtest.h>

#include "run_ehtm.h"
#include "test_support.h"

#include <sys/wait.h>
#include <array>
#include <cstdio>
#include <fstream>
#include <memory>
#include <sstream>
#include <string>
#include <vector>

namespace {

namespace test = ehtm::test;
using test::tempPath;

using test::Result;
using test::runEhtm;

const std::string kMuscle = test::sourcePath("models/muscles/viva_bilh.json");

TEST(EhtmCli, MuscleWritesTheDocumentedColumns) {
  const std::string out = tempPath("muscle.csv");
  const Result r =
      runEhtm("muscle --params " + kMuscle +
              " --lmtu 0.31 --duration 1.5 --stim \"0:0,0.1:0,0.1:1,1.1:1,1.1:0,"
              "1.5:0\" --out " +
              out);
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("real time"), std::string::npos);
  std::ifstream in(out);
  std::string header;
  std::getline(in, header);
  EXPECT_EQ(
      header,
      "t,stim,q,l_CE,v_CE,l_MTU,v_MTU,F_MTU,F_CE,F_PEE,F_SEE,F_SDE,stim_open,stim_"
      "feedback,stim_reflex,stim_golgi,stim_external,l_CE_delayed,v_CE_delayed,F_SEE_"
      "delayed");
  int rows = 0;
  std::string line, last;
  while (std::getline(in, line)) {
    ++rows;
    last = line;
  }
  EXPECT_EQ(rows, 1501);
  EXPECT_EQ(last.substr(0, 4), "1.5,");
}

TEST(EhtmCli, HelpExplainsUnits) {
  const Result r = runEhtm("muscle --help");
  EXPECT_EQ(r.exit_code, 0);
  EXPECT_NE(r.output.find("--lmtu"), std::string::npos);
  EXPECT_NE(r.output.find("[m]"), std::string::npos);
}

TEST(EhtmCli, BadInputExitsNonZeroAndNamesTheField) {
  const std::string bad = tempPath("bad_muscle.json");
  std::ofstream(bad) << R"({"F_max": -1, "l_CEopt": 0.1, "l_SEE0": 0.2})";
  Result r = runEhtm("muscle --params " + bad + " --lmtu 0.3 --out " + tempPath("x.csv"));
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.output.find(bad + ": field 'F_max' = -1"), std::string::npos) << r.output;

  r = runEhtm("muscle --params " + kMuscle + " --lmtu 0.3 --stim 0:1.5 --out " +
              tempPath("x.csv"));
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.output.find("[0, 1]"), std::string::npos) << r.output;

  r = runEhtm("muscle --params " + kMuscle + " --out " + tempPath("x.csv"));
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.output.find("--lmtu"), std::string::npos) << r.output;
}

TEST(EhtmCli, SimulateRunsBothArmsAndWritesPerMuscleColumns) {
  for (const char* arm : {"viva_female_arm", "thums_v3_male_arm"}) {
    const std::string out = tempPath(std::string(arm) + "_sim.csv");
    const Result r = runEhtm(
        "simulate --model " + test::sourcePath("models/") + arm + ".json --protocol " +
        test::sourcePath("experiments/examples/flexion_step.json --out ") + out);
    ASSERT_EQ(r.exit_code, 0) << r.output;
    EXPECT_NE(r.output.find("steps"), std::string::npos);
    std::ifstream in(out);
    std::string header, line;
    std::getline(in, header);
    const std::string prefix =
        "t,angle_deg,omega_deg_s,BILH_stim,BILH_stim_open,BILH_stim_feedback,BILH_stim_"
        "reflex,BILH_stim_golgi,"
        "BILH_stim_external,BILH_q,BILH_l_CE,BILH_v_CE,BILH_l_MTU,BILH_F_MTU,";
    EXPECT_EQ(header.rfind(prefix, 0), 0u) << header;
    EXPECT_NE(header.find("ECRL_F_MTU"), std::string::npos);
    int rows = 0;
    while (std::getline(in, line)) ++rows;
    EXPECT_EQ(rows, 2001);
    // OpenSim's motion file beside it: the elbow's angle in degrees.
    std::ifstream mot(tempPath(std::string(arm) + "_sim.mot"));
    std::vector<std::string> lines;
    while (std::getline(mot, line)) lines.push_back(line);
    ASSERT_EQ(lines.size(), 2001u + 7u);
    EXPECT_EQ(lines[2].rfind("nRows=2001 ", 0), 0u) << lines[2];
    EXPECT_EQ(lines[6], "time\telbow");
  }
}

TEST(EhtmCli, SimulateRunsEachControllerTypeOnBothArms) {
  for (const char* arm : {"viva", "thums"}) {
    const std::string model =
        test::sourcePath("models/") +
        (std::string(arm) == "viva" ? "viva_female_arm" : "thums_v3_male_arm") + ".json";
    for (const char* protocol :
         {"cocontraction_hold_90deg", "lambda_hold_90deg", "hybrid_kistemaker_hold_90deg",
          "hybrid_standard_hold_90deg", "reflex_drop"}) {
      const std::string out = tempPath(std::string(protocol) + "_" + arm + ".csv");
      const Result r = runEhtm("simulate --model " + model + " --protocol " +
                               test::sourcePath("experiments/examples/") + protocol +
                               "_" + arm + ".json --out " + out);
      EXPECT_EQ(r.exit_code, 0) << protocol << " " << arm << ": " << r.output;
      std::ifstream in(out);
      std::string line;
      int rows = -1;
      while (std::getline(in, line)) {
        EXPECT_EQ(line.find("nan"), std::string::npos) << protocol;
        ++rows;
      }
      EXPECT_GT(rows, 1000) << protocol;
    }
  }
}

// A short Kistemaker study (one step, 0.5 s): the first run optimises and
// caches the equilibria, the second reuses them; both write the table and the
// time series with the documented columns.
TEST(EhtmCli, ShortKistemakerStudyWritesTableAndTimeSeries) {
  const std::string dir = tempPath("kistemaker_short");
  const std::string protocol = tempPath("kistemaker_short.json");
  std::ofstream(protocol) << R"({"start_angle_deg": 45, "target_angles_deg": [95],
      "switch_times_s": [0.0], "end_time_s": 0.5, "optimisation": {"starts": 1},
      "source_arm": {"label": "viva_female"}, "target_arm": {"label": "thums_v3_male"}})";
  const std::string args = "kistemaker --protocol " + protocol + " --out " + dir +
                           " --female-model " + test::sourcePath(test::kFemaleArm) +
                           " --male-model " + test::sourcePath(test::kMaleArm);
  Result r = runEhtm(args + " --quiet");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  r = runEhtm(args);
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("equilibria of viva_female_arm from"), std::string::npos)
      << r.output;
  std::ifstream table(dir + "/table.csv");
  std::string header, line;
  std::getline(table, header);
  // One step, one step's columns (scoreColumns over the protocol's steps).
  EXPECT_EQ(header,
            "arm,controller,mse_deg2,paper_mse_deg2,peak_velocity_step1_deg_s,"
            "settling_time_step1_s");
  int rows = 0;
  while (std::getline(table, line)) {
    ++rows;
    std::vector<std::string> fields;
    std::stringstream ss(line);
    for (std::string f; std::getline(ss, f, ',');) fields.push_back(f);
    fields.resize(6);
    EXPECT_FALSE(fields[2].empty()) << line;  // mse_deg2
    EXPECT_FALSE(fields[4].empty()) << line;  // peak_velocity_step1_deg_s
  }
  EXPECT_EQ(rows, 8);  // two arms, four controllers
  for (const char* run : {"viva_female_alpha", "thums_v3_male_hybrid_kistemaker"}) {
    std::ifstream csv(dir + "/" + run + ".csv");
    std::getline(csv, header);
    EXPECT_EQ(header.rfind("t,angle_deg,omega_deg_s,reference_deg,BILH_stim,BILH_q,BILH_"
                           "l_CE,BILH_F_MTU,",
                           0),
              0u)
        << header;
    int n = 0;
    while (std::getline(csv, line)) ++n;
    EXPECT_EQ(n, 501);
    EXPECT_TRUE(std::ifstream(dir + "/" + run + ".sto").good());
  }
  EXPECT_TRUE(std::ifstream(dir + "/table.md").good());
}

TEST(EhtmCli, IsometricRejectsABadIntegratorChoice) {
  const std::string model = test::sourcePath(test::kFemaleArm);
  const std::string out = tempPath("iso_bad");
  Result r =
      runEhtm("isometric --model " + model + " --out " + out + " --integrator foo");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.output.find("--integrator: field 'name' = \"foo\" is not one of rk_merson"),
            std::string::npos)
      << r.output;
  r = runEhtm("isometric --model " + model + " --out " + out +
              " --integrator explicit_euler");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.output.find("(--integrator, --accuracy, --fixed-step): integrator "
                          "explicit_euler needs fixed_step_s > 0"),
            std::string::npos)
      << r.output;
  r = runEhtm("isometric --model " + model + " --out " + out + " --accuracy 2");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.output.find("field 'accuracy' = 2"), std::string::npos) << r.output;
}

TEST(EhtmCli, TorqueAnglePrintsPeaks) {
  const Result r = runEhtm("torque-angle --model " +
                           test::sourcePath("models/thums_v3_male_arm.json --out ") +
                           tempPath("ta.csv"));
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("peak flexor torque"), std::string::npos) << r.output;
}

TEST(EhtmCli, SimulateBadProtocolExitsTwo) {
  const std::string bad = tempPath("bad_protocol.json");
  std::ofstream(bad)
      << R"({"start_angle_deg": 90, "duration_s": 1, "stimulation": {"DELT": 0.2}})";
  const Result r = runEhtm("simulate --model " +
                           test::sourcePath("models/viva_female_arm.json --protocol ") +
                           bad + " --out " + tempPath("y.csv"));
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.output.find("\"DELT\""), std::string::npos) << r.output;
}

}  // namespace

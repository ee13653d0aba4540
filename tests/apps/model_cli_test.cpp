// The commands on OpenSim models: `ehtm model` (the summary), `ehtm simulate
// --model X.osim` (the bundled Arm26 protocol, columns per coordinate) and
// `ehtm geometry` (a table per posture), and their bad inputs (exit 2,
// naming the file and the element, field, row or column).

#include <gtest/gtest.h>

#include <algorithm>
#include <fstream>
#include <sstream>

#include "common/input_file.h"
#include "run_ehtm.h"
#include "test_support.h"

namespace ehtm {
namespace {

TEST(ModelCli, PrintsArm26sCoordinatesAndItsMusclesAsEhtms) {
  const test::Result r =
      test::runEhtm("model " + test::sourcePath("models/opensim/arm26.osim"));
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_TRUE(test::containsAll(
      r.output, {"| r_elbow_flex | rotational | 0 | [0, 130] | no |",
                 "| r_shoulder_elev | rotational | 0 | [-90, 180] | no |",
                 "| TRIlong | Thelen2003Muscle | 798.52 | 0.134 | 0.143 | 12 | 5 | 3 |",
                 "| BRA | Thelen2003Muscle | 987.26 | 0.0858 | 0.0535 | 0 | 2 | 1 |",
                 "skipped MarkerSet (3 objects)"}))
      << r.output;
}

TEST(ModelCli, PrintsTheElbowFormatAsAModel) {
  const test::Result r =
      test::runEhtm("model " + test::sourcePath("models/viva_female_arm.json"));
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_TRUE(
      test::containsAll(r.output, {"| elbow | PinJoint | ground | forearm | elbow |",
                                   "| elbow | rotational | 0 | [0, 150] | no |",
                                   "| TRLO_cylinder | WrapCylinder | ground |"}))
      << r.output;
}

TEST(ModelCli, AnUnsupportedElementOrAMissingFileExitsTwoNamingIt) {
  std::string s = readInputFile(test::sourcePath("tests/data/osim/pendulum_4x.osim"));
  s.replace(s.find("<WrapSphere name=\"knob\">"), 24, "<WrapTorus name=\"knob\">");
  s.replace(s.find("</WrapSphere>"), 13, "</WrapTorus>");
  const std::string path = test::tempPath("model_cli_torus.osim");
  std::ofstream(path) << s;
  test::expectExit("model " + path, 2, {path, "WrapTorus 'knob'", "not supported"});
  test::expectExit("model " + test::tempPath("model_cli_missing.osim"), 2,
                   {"model_cli_missing.osim"});
}

TEST(ModelCli, SimulatesArm26UnderTheBundledProtocol) {
  const std::string out = test::tempPath("model_cli_arm26_run.csv");
  const test::Result r = test::runEhtm(
      "simulate --model " + test::sourcePath("models/opensim/arm26.osim") +
      " --protocol " + test::sourcePath("experiments/arm26/cocontraction_hold.json") +
      " --out " + out);
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const std::string csv = readInputFile(out);
  EXPECT_EQ(csv.rfind("t,r_shoulder_elev_deg,r_shoulder_elev_deg_s,r_elbow_flex_deg,"
                      "r_elbow_flex_deg_s,TRIlong_stim,",
                      0),
            0u)
      << csv.substr(0, 200);
  EXPECT_EQ(std::count(csv.begin(), csv.end(), '\n'), 3002);  // header + 0..3 s by 1 ms

  // Beside it, OpenSim's motion file: the coordinates in degrees, the CSV's
  // numbers in the CSV's rows.
  const std::string mot = readInputFile(test::tempPath("model_cli_arm26_run.mot"));
  EXPECT_TRUE(
      test::containsAll(mot, {"\nnRows=3001 ", "\nnColumns=3\n", "\ninDegrees=yes\n",
                              "endheader\ntime\tr_shoulder_elev\tr_elbow_flex\n"}))
      << mot.substr(0, 300);
  const auto last = [](const std::string& text, char sep) {
    const std::size_t end = text.size() - 1, begin = text.rfind('\n', end - 1) + 1;
    std::vector<std::string> cells;
    std::stringstream row(text.substr(begin, end - begin));
    for (std::string cell; std::getline(row, cell, sep);) cells.push_back(cell);
    return cells;
  };
  const std::vector<std::string> c = last(csv, ','), m = last(mot, '\t');
  ASSERT_EQ(m.size(), 3u);
  EXPECT_EQ(m[0], c[0]);
  EXPECT_EQ(m[1], c[1]);  // r_shoulder_elev_deg
  EXPECT_EQ(m[2], c[3]);  // r_elbow_flex_deg
}

TEST(ModelCli, GeometryWritesEachMusclesLengthAndMomentArms) {
  const std::string at = test::tempPath("model_cli_postures.csv"),
                    out = test::tempPath("model_cli_geometry.csv");
  std::ofstream(at) << "r_elbow_flex,r_shoulder_elev\n0.5,0.1\n1.5,0.2\n";
  const test::Result r =
      test::runEhtm("geometry --model " + test::sourcePath("models/opensim/arm26.osim") +
                    " --at " + at + " --out " + out);
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const std::string csv = readInputFile(out);
  EXPECT_TRUE(test::containsAll(
      csv, {"r_shoulder_elev,r_elbow_flex,TRIlong_l_MTU_m,"
            "TRIlong_r_r_shoulder_elev_m,TRIlong_r_r_elbow_flex_m,",
            "BRA_l_MTU_m,BRA_r_r_elbow_flex_m\n", "\n0.1,0.5,", "\n0.2,1.5,"}))
      << csv;
}

TEST(ModelCli, BadPosturesAndProtocolsExitTwoNamingThem) {
  const std::string model = test::sourcePath("models/opensim/arm26.osim");
  const std::string at = test::tempPath("model_cli_bad_postures.csv"),
                    out = test::tempPath("model_cli_bad_geometry.csv");
  std::ofstream(at) << "r_elbow_flex,knee\n0.5,0.1\n";
  test::expectExit("geometry --model " + model + " --at " + at + " --out " + out, 2,
                   {at, "'knee'", "not a coordinate"});
  std::ofstream(at) << "r_elbow_flex\n0.5\nnan\n";
  test::expectExit("geometry --model " + model + " --at " + at + " --out " + out, 2,
                   {at, "row 2", "'r_elbow_flex'", "not a finite number"});
  std::ofstream(at) << "r_elbow_flex\n1e4\n";
  test::expectExit("geometry --model " + model + " --at " + at + " --out " + out, 2,
                   {at, "row 1", "r_elbow_flex", "10000", "unclamped"});
  const std::string protocol = test::tempPath("model_cli_bad_protocol.json");
  std::ofstream(protocol) << R"({"duration_s": 1, "stimulation": {"biceps": 0.2}})";
  test::expectExit("simulate --model " + model + " --protocol " + protocol + " --out " +
                       test::tempPath("model_cli_bad_run.csv"),
                   2, {protocol, "stimulation", "biceps", "not a muscle"});
}

}  // namespace
}  // namespace ehtm

// `ehtm model`: an OpenSim model's summary, and its bad inputs (exit 2,
// naming the file and the element).

#include <gtest/gtest.h>

#include <fstream>

#include "common/input_file.h"
#include "run_ehtm.h"
#include "test_support.h"

namespace ehtm {
namespace {

TEST(ModelCli, PrintsArm26sCoordinatesAndItsMusclesAsEhtms) {
  const test::Result r = test::runEhtm("model " + test::sourcePath("models/opensim/arm26.osim"));
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_TRUE(test::containsAll(
      r.output, {"| r_elbow_flex | rotational | 0 | [0, 130] | no |",
                 "| r_shoulder_elev | rotational | 0 | [-90, 180] | no |",
                 "| TRIlong | Thelen2003Muscle | 798.52 | 0.134 | 0.143 | 12 | 5 | 3 |",
                 "| BRA | Thelen2003Muscle | 987.26 | 0.0858 | 0.0535 | 0 | 2 | 1 |",
                 "skipped MarkerSet (3 objects)"}))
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

}  // namespace
}  // namespace ehtm

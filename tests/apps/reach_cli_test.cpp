// `ehtm optimise --postures`, `ehtm reach` and `ehtm export osim` from the
// command line: their files, and their bad inputs (exit 2, naming the file,
// the option or the field).

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>

#include "common/field_table.h"
#include "common/input_file.h"
#include "run_ehtm.h"
#include "test_support.h"

namespace ehtm {
namespace {

const std::string kArm26 = "models/opensim/arm26.osim";

std::string write(const std::string& name, const std::string& text) {
  const std::string path = test::tempPath(name);
  std::ofstream(path) << text;
  return path;
}

TEST(ReachCli, OptimisesPosturesOfArm26AndWritesThemWithTheirTolerances) {
  const std::string postures =
      write("cli_postures.json", R"([{"r_shoulder_elev": 20, "r_elbow_flex": 60}])");
  const std::string out = test::tempPath("cli_postures_eps.json");
  const test::Result r =
      test::runEhtm("optimise --model " + test::sourcePath(kArm26) + " --postures " +
                    postures + " --starts 1 --quiet --out " + out);
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const nlohmann::json eps = readJsonFile(out);
  EXPECT_EQ(eps["equilibria"][0]["posture_deg"]["r_elbow_flex"], 60.0);
  EXPECT_FALSE(eps["equilibria"][0].contains("target_deg"));
  EXPECT_EQ(eps["eps_angle_deg"], 0.5);
  EXPECT_TRUE(test::containsAll(r.output, {"posture", "r_elbow_flex 60 (achieved"}));

  test::expectExit("optimise --model " + test::sourcePath(kArm26) + " --postures " +
                       write("cli_postures_bad.json", R"({"r_elbow_flex": 60})") +
                       " --out " + out,
                   2, {"cli_postures_bad.json", "a JSON list"});
  test::expectExit("optimise --model " + test::sourcePath(kArm26) + " --postures " +
                       write("cli_postures_range.json",
                             R"([{"r_shoulder_elev": 20, "r_elbow_flex": 160}])") +
                       " --out " + out,
                   2, {"cli_postures_range.json: posture 0", "r_elbow_flex", "160"});
  test::expectExit("optimise --model " + test::sourcePath(kArm26) + " --postures " +
                       postures + " --angles 30 --out " + out,
                   2, {"--angles", "--postures"});
}

TEST(ReachCli, TheReachStudyWritesItsTablesRunsAndReport) {
  nlohmann::json p = readJsonFile(test::sourcePath("experiments/arm26/reach.json"));
  p["controllers"] = {"hybrid_standard"};
  p["end_time_s"] = 1.0;
  p["switch_times_s"] = {0.0, 0.5};
  const std::string protocol = write("cli_reach.json", p.dump());
  const std::string out = test::tempPath("cli_reach");
  const test::Result r =
      test::runEhtm("reach --model " + test::sourcePath(kArm26) + " --protocol " +
                    protocol + " --quiet --out " + out);
  ASSERT_EQ(r.exit_code, 0) << r.output;
  for (const char* f : {"eps.json", "reference.csv", "hybrid_standard.csv",
                        "hybrid_standard.mot", "table.md", "table.csv", "report.html"})
    EXPECT_TRUE(std::filesystem::is_regular_file(out + "/" + f)) << f;
  EXPECT_TRUE(test::containsAll(r.output, {"| hybrid_standard |", "MSE r_elbow_flex"}));
  // The equilibria it wrote are the study's own the next time.
  const test::Result again =
      test::runEhtm("reach --model " + test::sourcePath(kArm26) + " --protocol " +
                    protocol + " --eps " + out + "/eps.json --quiet --out " + out + "2");
  ASSERT_EQ(again.exit_code, 0) << again.output;
  EXPECT_EQ(readInputFile(out + "/table.csv"), readInputFile(out + "2/table.csv"));

  p["switch_times_s"] = {0.0};
  test::expectExit("reach --model " + test::sourcePath(kArm26) + " --protocol " +
                       write("cli_reach_bad.json", p.dump()) + " --out " + out,
                   2, {"cli_reach_bad.json", "switch_times_s"});
  test::expectExit("reach --model " + test::sourcePath(kArm26) + " --protocol " +
                       protocol + " --eps " +
                       test::sourcePath("experiments/kistemaker2006/protocol.json") +
                       " --out " + out,
                   2, {"protocol.json"});
}

TEST(ReachCli, ExportsTheElbowAsAnOpenSimModelThatReadsBack) {
  const std::string out = test::tempPath("cli_export/viva.osim");
  std::filesystem::create_directories(test::tempPath("cli_export"));
  const test::Result r = test::runEhtm(
      "export osim --model " + test::sourcePath(test::kFemaleArm) + " --out " + out);
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_TRUE(test::containsAll(r.output, {"quadrant -x", "viva.ehtm.json"}));
  const test::Result model = test::runEhtm("model " + out);
  ASSERT_EQ(model.exit_code, 0) << model.output;
  EXPECT_TRUE(test::containsAll(
      model.output,
      {"Millard2012EquilibriumMuscle", "| elbow | PinJoint | ground | forearm |"}));
  test::expectExit("export osim --model " + test::sourcePath(test::kFemaleArm) +
                       " --out " + test::tempPath("cli_export/viva.json"),
                   2, {"--out", "must end in .osim"});
}

}  // namespace
}  // namespace ehtm

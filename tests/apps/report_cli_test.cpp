// `ehtm report` run as a user runs it: a page of runs, and each kind of bad
// input an exit 2 naming what is wrong.

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "run_ehtm.h"
#include "test_support.h"

namespace {

namespace fs = std::filesystem;
namespace test = ehtm::test;
using test::expectExit;
using test::runEhtm;

const std::string kArm = test::dataPath("two_muscle_arm.json");
// The study's inputs by absolute path: the test runs in the build folder.
const std::string kStudyInputs = " --protocol " +
                                 test::sourcePath(test::kKistemakerProtocol) +
                                 " --source-model " + test::sourcePath(test::kFemaleArm) +
                                 " --target-model " + test::sourcePath(test::kMaleArm);

// Each test its own file: ctest runs them at once.
std::string runCsv(const std::string& name) {
  const std::string csv = test::tempPath(name + ".csv");
  const test::Result r =
      runEhtm("simulate --model " + kArm + " --protocol " +
              test::dataPath("two_muscle_protocol.json") + " --out " + csv);
  EXPECT_EQ(r.exit_code, 0) << r.output;
  return csv;
}

TEST(ReportCli, WritesAPageOfRuns) {
  const std::string csv = runCsv("report_cli_page");
  const std::string page = test::tempPath("report_cli_page.html");
  fs::remove(page);
  const test::Result r = runEhtm("report " + csv + " --model " + kArm);
  ASSERT_EQ(r.exit_code, 0) << r.output;
  std::ifstream in(page);
  std::stringstream text;
  text << in.rdbuf();
  EXPECT_NE(text.str().find("\"panels\":[{"), std::string::npos);
  EXPECT_NE(text.str().find("report_cli_page"), std::string::npos);
}

TEST(ReportCli, BadInputsAreInputErrors) {
  const std::string csv = runCsv("report_cli_bad");
  expectExit("report", 2, {"inputs"});
  expectExit("report " + csv, 2, {"--model", "required"});
  expectExit("report /nonexistent/run.csv --model " + kArm, 2, {"/nonexistent/run.csv"});
  expectExit("report " + csv + " --model " + kArm + " --frame-step 5", 2,
             {"--frame-step"});
  expectExit("report " + csv + " --model " + kArm + " --plot-points 3", 2,
             {"--plot-points"});
  const std::string dir = test::tempPath("report_cli_folder");
  fs::remove_all(dir);
  fs::create_directories(dir);
  expectExit("report " + dir + kStudyInputs, 2, {dir + "/table.csv"});
  std::ofstream(dir + "/table.csv") << "arm,controller\nsomeone_else,alpha\n";
  expectExit("report " + dir + kStudyInputs, 2,
             {"someone_else", "neither of the protocol's"});
  std::ofstream(dir + "/table.csv") << "arm,controller\nviva_female,../../etc\n";
  expectExit("report " + dir + kStudyInputs, 2, {"../../etc", "letters, digits"});
  // An output that is a folder is refused, not replaced.
  expectExit("report " + csv + " --model " + kArm + " --out " + dir, 2, {dir});
  expectExit("report " + dir + " " + csv + " --model " + kArm, 2, {"a folder"});
}

}  // namespace

// The `ehtm` program run as a user runs it.

#include <gtest/gtest.h>

#include <array>
#include <cstdio>
#include <fstream>
#include <memory>
#include <sstream>
#include <string>
#include <sys/wait.h>

namespace {

struct Result {
  int exit_code;
  std::string output;  // stdout and stderr
};

Result runEhtm(const std::string& args) {
  const std::string command = std::string(EHTM_BINARY) + " " + args + " 2>&1";
  std::unique_ptr<FILE, int (*)(FILE*)> pipe(popen(command.c_str(), "r"), pclose);
  std::string output;
  std::array<char, 4096> buffer{};
  while (fgets(buffer.data(), buffer.size(), pipe.get()) != nullptr) output += buffer.data();
  const int status = pclose(pipe.release());
  return {WEXITSTATUS(status), output};
}

std::string tempPath(const std::string& name) {
  return ::testing::TempDir() + "/" + name;
}

const std::string kMuscle = std::string(EHTM_SOURCE_DIR) + "/models/muscles/viva_bilh.json";

TEST(EhtmCli, MuscleWritesTheDocumentedColumns) {
  const std::string out = tempPath("muscle.csv");
  const Result r = runEhtm("muscle --params " + kMuscle +
                           " --lmtu 0.31 --duration 1.5 --stim \"0:0,0.1:0,0.1:1,1.1:1,1.1:0,"
                           "1.5:0\" --out " + out);
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("real time"), std::string::npos);
  std::ifstream in(out);
  std::string header;
  std::getline(in, header);
  EXPECT_EQ(header, "t,stim,q,l_CE,v_CE,l_MTU,v_MTU,F_MTU,F_CE,F_PEE,F_SEE,F_SDE");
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

}  // namespace

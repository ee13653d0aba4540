// Reliability round III through the `ehtm` program: what an input names can
// neither escape --out nor replace what is not a regular file; every input
// file passes one gate; every run is bounded in work and output.

#include <gtest/gtest.h>
#include <sys/stat.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "common/field_table.h"
#include "run_ehtm.h"
#include "test_support.h"

namespace {

namespace fs = std::filesystem;
namespace test = ehtm::test;
using nlohmann::json;
using test::containsAll;
using test::dataPath;
using test::expectExit;
using test::runEhtm;
using test::sourcePath;
using test::tempPath;

const std::string kTwoArm = dataPath("two_muscle_arm.json");

std::string writeText(const std::string& name, const std::string& text) {
  const std::string path = tempPath(name);
  std::ofstream(path) << text;
  return path;
}


std::string simulate(const std::string& protocol, const std::string& out) {
  return "simulate --model " + kTwoArm + " --protocol " + protocol + " --out " + out;
}

// The relaxed protocol with `changes`, in its own file `name` (the tests of
// this binary run in parallel: no two share a file).
std::string relaxed(const json& changes, const std::string& name) {
  json p = ehtm::readJsonFile(sourcePath("experiments/examples/relaxed_3s.json"));
  p.merge_patch(changes);
  return writeText(name, p.dump());
}

TEST(Bounds, AnOutputNeverReplacesASymlinkAFifoOrAFolder) {
  const std::string dir = tempPath("bounds_out");
  fs::remove_all(dir);
  fs::create_directories(dir + "/folder");
  const std::string target = dir + "/target.csv";
  std::ofstream(target) << "keep me\n";
  fs::create_symlink(target, dir + "/link.csv");
  ASSERT_EQ(::mkfifo((dir + "/fifo.csv").c_str(), 0600), 0);
  const std::string protocol = sourcePath("experiments/examples/relaxed_3s.json");
  for (const auto& [name, what] :
       {std::pair{"link.csv", "a symbolic link"},
        std::pair{"fifo.csv", "not a regular file"}, std::pair{"folder", "a folder"}}) {
    expectExit(simulate(protocol, dir + "/" + name), 2, {dir + "/" + name, what});
  }
  EXPECT_TRUE(fs::is_symlink(dir + "/link.csv"));
  std::ifstream in(target);
  std::string line;
  std::getline(in, line);
  EXPECT_EQ(line, "keep me");
  EXPECT_TRUE(fs::is_directory(dir + "/folder"));
}

TEST(Bounds, InputFilesThatAreNotRegularOrAreHugeOrMalformedExitTwo) {
  const std::string dir = tempPath("bounds_in");
  fs::remove_all(dir);
  fs::create_directories(dir);
  expectExit(simulate(dir, tempPath("o.csv")), 2, {dir, "directory"});
  // Read only: /dev/zero would be endless as JSON.
  expectExit("simulate --model /dev/zero --protocol x --out " + tempPath("o.csv"), 2, {});
  expectExit("muscle --params /dev/zero --lmtu 0.3 --out " + tempPath("o.csv"), 2,
             {"/dev/zero", "not a regular file"});
  // A sparse file larger than the limit (no disk used).
  const std::string big = dir + "/big.json";
  { std::ofstream(big) << "{}"; }
  fs::resize_file(big, (std::uintmax_t{300} << 20));
  expectExit("muscle --params " + big + " --lmtu 0.3 --out " + tempPath("o.csv"), 2,
             {big, "more than an input file may have", "256 MiB"});
  // A key given twice, and nesting beyond the bound.
  const std::string twice = writeText(
      "twice.json", R"({"F_max": 100, "l_CEopt": 0.1, "l_SEE0": 0.2, "F_max": 200})");
  expectExit("muscle --params " + twice + " --lmtu 0.3 --out " + tempPath("o.csv"), 2,
             {twice, "field 'F_max' is given twice"});
  const std::string deep =
      writeText("deep.json", std::string(100000, '[') + std::string(100000, ']'));
  expectExit("muscle --params " + deep + " --lmtu 0.3 --out " + tempPath("o.csv"), 2,
             {deep, "nested deeper than 64"});
}

TEST(Bounds, RunsAreBoundedInWorkAndOutputUpFrontOrFailWithExitThree) {
  expectExit(
      simulate(relaxed({{"integrator", {{"fixed_step_s", 1e-12}}}}, "bounds_tiny_step.json"),
               tempPath("bounds_tiny_step.csv")),
      2, {"fixed_step_s", "1e-12", "max_steps"});
  expectExit(simulate(relaxed({{"dt_out_s", 1e-9}}, "bounds_rows.json"),
                      tempPath("bounds_rows.csv")),
             2,
             {"dt_out_s", "3000000001 rows", "more than the 100000000"});
  const std::string out = tempPath("bounded.csv");
  const test::Result r =
      runEhtm(simulate(relaxed({{"integrator", {{"max_steps", 50}}}}, "bounds_steps.json"), out));
  EXPECT_EQ(r.exit_code, 3) << r.output;
  EXPECT_TRUE(containsAll(r.output, {"max_steps = 50", "simulation failed at t ="}));
  EXPECT_TRUE(fs::is_regular_file(out));  // the rows up to then are kept
  // Absurd magnitudes are refused, not simulated.
  json arm = ehtm::readJsonFile(kTwoArm);
  arm["gravity_m_s2"] = {0, -1e30, 0};
  const std::string heavy = writeText("heavy_arm.json", arm.dump());
  expectExit("simulate --model " + heavy + " --protocol " +
                 sourcePath("experiments/examples/relaxed_3s.json") + " --out " +
                 tempPath("o.csv"),
             2, {heavy, "gravity_m_s2[1]", "-1e+30"});
  arm = ehtm::readJsonFile(kTwoArm);
  arm["forearm"]["mass_kg"] = 1e308;
  const std::string massive = writeText("massive_arm.json", arm.dump());
  expectExit("simulate --model " + massive + " --protocol " +
                 sourcePath("experiments/examples/relaxed_3s.json") + " --out " +
                 tempPath("o.csv"),
             2, {massive, "mass_kg", "1e+308"});
}

TEST(Bounds, ALabelInAProtocolNeverNamesAFileOutsideOut) {
  json p = ehtm::readJsonFile(dataPath("two_muscle_kistemaker.json"));
  p["source_arm"]["label"] = "../escaped";
  const std::string path = writeText("escape_protocol.json", p.dump());
  const std::string out = tempPath("escape_out");
  fs::remove_all(out);
  expectExit("kistemaker --quiet --protocol " + path + " --source-model " + kTwoArm +
                 " --target-model " + kTwoArm + " --out " + out,
             2, {path, "label", "../escaped", "letters, digits"});
  EXPECT_FALSE(fs::exists(tempPath("escaped_eps.json")));
}

TEST(Bounds, EveryMuscleIsAGroupInAProtocolsControllers) {
  const std::string protocol =
      relaxed({{"duration_s", 0.05},
               {"controllers", {{"*", {{"type", "alpha"}, {"stim_open", 0.2}}}}}},
              "bounds_every_muscle.json");
  const std::string out = tempPath("every_muscle.csv");
  const test::Result r = runEhtm(simulate(protocol, out));
  ASSERT_EQ(r.exit_code, 0) << r.output;
  std::ifstream in(out);
  std::string header, row;
  std::getline(in, header);
  std::getline(in, row);
  // Both muscles' open-loop STIM is the one given to "*".
  std::vector<std::string> names, values;
  std::stringstream hs(header), rs(row);
  for (std::string c; std::getline(hs, c, ',');) names.push_back(c);
  for (std::string v; std::getline(rs, v, ',');) values.push_back(v);
  int found = 0;
  for (std::size_t i = 0; i < names.size(); ++i) {
    if (names[i].size() > 10 && names[i].substr(names[i].size() - 10) == "_stim_open") {
      EXPECT_DOUBLE_EQ(std::stod(values[i]), 0.2) << names[i];
      ++found;
    }
  }
  EXPECT_EQ(found, 2);
}

// Every command that writes, run from an empty folder with its outputs in
// out/ there and inputs that name files ("../" in labels and titles): nothing
// appears anywhere but in out/.
TEST(Bounds, NoCommandWritesOutsideOut) {
  const fs::path sandbox = fs::path(tempPath("sandbox"));
  fs::remove_all(sandbox);
  const fs::path work = sandbox / "work", in = sandbox / "in";
  fs::create_directories(work / "out");
  fs::create_directories(in);
  json k = ehtm::readJsonFile(dataPath("two_muscle_kistemaker.json"));
  k["target_arm"]["label"] = "../../escaped";
  std::ofstream(in / "escape.json") << k.dump();
  std::ofstream(in / "deck.k") << "*KEYWORD\n*MAT_USER_DEFINED_MATERIAL_MODELS_TITLE\n../../../escaped\n"
                                  "1,1e-6,41,40,1200,0,31,32\n0,0,0,0,0,0\n1,-0.1,0.005,0.02,0.4,0,0,0\n"
                                  "300.,.1,.45,1.5,.45,3.,.2,2.\n2.,1.5,.95,2.5,2.,.15,.0425,.017\n"
                                  "120.,0,.3,.01,0,0,0,0\n0,0,0,0,0,0,0,0\n*END\n";
  const std::string relaxed = sourcePath("experiments/examples/relaxed_3s.json");
  const std::string eps = dataPath("two_muscle_eps.json");
  const std::string out = (work / "out").string();
  for (const std::string& args :
       {"muscle --params " + dataPath("muscle.json") + " --lmtu 0.3 --duration 0.05 --out " +
            out + "/m.csv",
        "simulate --model " + kTwoArm + " --protocol " + relaxed + " --out " + out + "/s.csv",
        "transfer --from-model " + kTwoArm + " --eps " + eps + " --to-model " + kTwoArm +
            " --iterations 1 --out " + out + "/t.json",
        "kistemaker --quiet --protocol " + (in / "escape.json").string() + " --source-model " +
            kTwoArm + " --target-model " + kTwoArm + " --out " + out + "/k",
        "kistemaker --quiet --protocol " + dataPath("two_muscle_kistemaker.json") +
            " --source-model " + kTwoArm + " --target-model " + kTwoArm + " --out " + out + "/k2",
        "export lsdyna --model " + kTwoArm + " --eps " + eps + " --protocol " +
            dataPath("two_muscle_kistemaker.json") + " --out " + out + "/deck",
        "import lsdyna " + (in / "deck.k").string() + " --out " + out + "/imported"}) {
    const test::Result r = runEhtm(args, work.string());
    EXPECT_FALSE(r.signalled) << args << "\n" << r.output;
    EXPECT_LE(r.exit_code, 3) << args << "\n" << r.output;
  }
  for (const auto& entry : fs::recursive_directory_iterator(sandbox)) {
    const std::string p = entry.path().string();
    const bool inside = p.rfind(out, 0) == 0 || p.rfind(in.string(), 0) == 0 ||
                        entry.path() == work || entry.path() == in;
    EXPECT_TRUE(inside) << p << " was written outside out/";
  }
  EXPECT_TRUE(fs::is_regular_file(work / "out" / "imported" / "escaped.json"));
  EXPECT_FALSE(fs::exists(sandbox.parent_path() / "escaped.json"));
  EXPECT_FALSE(fs::exists(sandbox.parent_path() / "escaped_eps.json"));
}

}  // namespace

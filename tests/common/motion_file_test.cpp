// lib/common/motion_file: the header OpenSim's Storage reads (the row count
// it parses from the field left for it, the column count with time, degrees
// declared), the labels and the rows as written; the path beside a CSV.

#include "common/motion_file.h"

#include <gtest/gtest.h>

#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <sstream>

#include "test_support.h"

namespace ehtm {
namespace {

std::vector<std::string> lines(const std::string& path) {
  std::ifstream in(path);
  std::vector<std::string> out;
  for (std::string line; std::getline(in, line);) out.push_back(line);
  return out;
}

TEST(MotionFile, WritesOpenSimsHeaderItsLabelsAndRows) {
  const std::string path = test::tempPath("motion_file_test.mot");
  {
    MotionFile mot(path, "arm26", {"r_shoulder_elev", "r_elbow_flex"});
    for (int k = 0; k < 3; ++k) mot.row(0.5 * k, {10.0 * k, 90.0 - k});
    mot.commit();
  }
  const std::vector<std::string> l = lines(path);
  ASSERT_EQ(l.size(), 10u);
  EXPECT_EQ(l[0], "arm26");
  EXPECT_EQ(l[1], "version=1");
  // OpenSim's Storage reads the count with atoi, its table adapter trims it.
  EXPECT_EQ(l[2].rfind("nRows=", 0), 0u);
  EXPECT_EQ(std::atoi(l[2].c_str() + 6), 3);
  EXPECT_EQ(l[2].find_first_not_of(' ', 7), std::string::npos) << l[2];
  EXPECT_EQ(l[3], "nColumns=3");
  EXPECT_EQ(l[4], "inDegrees=yes");
  EXPECT_EQ(l[5], "endheader");
  EXPECT_EQ(l[6], "time\tr_shoulder_elev\tr_elbow_flex");
  EXPECT_EQ(l[7], "0\t0\t90");
  EXPECT_EQ(l[9], "1\t20\t88");
  std::remove(path.c_str());
}

TEST(MotionFile, SitsBesideItsCsv) {
  EXPECT_EQ(motionPathBeside("out/run.csv"), "out/run.mot");
  EXPECT_EQ(motionPathBeside("out/run"), "out/run.mot");
  EXPECT_EQ(motionPathBeside("out/run.mot"), "out/run.mot.mot");
  EXPECT_EQ(motionPathBeside(".csv"), ".csv.mot");
}

}  // namespace
}  // namespace ehtm

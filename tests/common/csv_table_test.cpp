// CSV files read back (common/csv_table.h): what writeCsv writes reads back
// to the same numbers, and each kind of bad file is an error naming it.

#include "common/csv_table.h"

#include <gtest/gtest.h>

#include <fstream>

#include "common/input_error.h"
#include "test_support.h"

namespace ehtm {
namespace {

std::string fileWith(const std::string& name, const std::string& text) {
  const std::string path = test::tempPath(name);
  std::ofstream(path) << text;
  return path;
}

TEST(CsvTable, WhatWriteCsvWritesReadsBack) {
  TimeSeries s{{"t", "angle_deg", "BRAC_F_MTU"}, {{0, 45, 1.25e-3}, {0.001, 45.5, 1e6}}};
  const std::string path = test::tempPath("csv_table_round_trip.csv");
  writeCsv(s, path);
  const TimeSeries back = readTimeSeriesCsv(path);
  EXPECT_EQ(back.columns, s.columns);
  EXPECT_EQ(back.rows, s.rows);  // 10 significant digits hold these exactly
}

TEST(CsvTable, CellsAreKeptAsTextWithEmptyOnes) {
  const CsvTable t =
      parseCsvTable("arm,controller,mse\r\na,lambda,\n\nb,alpha,3.5\n", "x");
  ASSERT_EQ(t.rows.size(), 2u);
  EXPECT_EQ(t.rows[0][2], "");
  EXPECT_EQ(t.rows[1][1], "alpha");
  EXPECT_EQ(t.column("mse", "x"), 2u);
  try {
    t.column("speed", "x.csv");
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(
        std::string(e.what()).find("no column 'speed' (columns: arm, controller, mse)"),
        std::string::npos);
  }
}

TEST(CsvTable, BadFilesAreErrorsNamingTheFileRowAndColumn) {
  const auto message = [](const std::string& text) {
    try {
      readTimeSeriesCsv(fileWith("csv_table_bad.csv", text));
    } catch (const InputError& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_NE(message("").find("no header"), std::string::npos);
  EXPECT_NE(message("t,a\n0,1,2\n").find("row 2 has 3 cells, the header 2"),
            std::string::npos);
  EXPECT_NE(message("x,a\n0,1\n").find("first column must be 't'"), std::string::npos);
  EXPECT_NE(message("t,a\n0,nan\n").find("data row 1, column a: 'nan' is not a finite"),
            std::string::npos);
  EXPECT_NE(message("t,a\n0,1\n0,2\n").find("t must increase"), std::string::npos);
  EXPECT_NE(message("t,a\n").find("no data rows"), std::string::npos);
  EXPECT_NE(message("t,a\n0,1e999\n").find("not a finite number"), std::string::npos);
}

}  // namespace
}  // namespace ehtm

#pragma once
// A table of numbers over time (the first column is t [s]) and its two file
// forms: CSV, and OpenSim's .sto (a header that states the row count, then
// tab-separated rows). Both are written under a temporary name and renamed
// when complete (common/output_file.h).

#include <string>
#include <vector>

namespace ehtm {

struct TimeSeries {
  std::vector<std::string> columns;  ///< "t", then the named signals with units
  std::vector<std::vector<double>> rows;
};

void writeCsv(const TimeSeries& series, const std::string& path);
/// `name` is the .sto header's first line; angles are in degrees (inDegrees=yes).
void writeSto(const TimeSeries& series, const std::string& name, const std::string& path);

}  // namespace ehtm

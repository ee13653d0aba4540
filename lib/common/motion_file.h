#pragma once
// OpenSim's motion file (.mot), as OpenSim 4's Storage writes it: a name,
// version=1, nRows, nColumns, inDegrees=yes and endheader, then the column
// labels and one tab-separated row per output time: time [s], then each
// coordinate, rotations in degrees and translations in metres. The OpenSim
// GUI plays it on a model whose coordinates it names. Written on an
// OutputFile (never half written under its final name); the row count,
// known only at the end, fills a field the header leaves for it (both of
// OpenSim's readers trim the blanks after a value).

#include <string>
#include <vector>

#include "common/output_file.h"

namespace ehtm {

class MotionFile {
 public:
  MotionFile(const std::string& path, const std::string& name,
             const std::vector<std::string>& coordinates);
  /// A row: the time [s] and one value per coordinate, all finite.
  void row(double t, const std::vector<double>& values);
  void commit();

 private:
  OutputFile file_;
  std::size_t columns_;
  std::streampos rows_field_;
  long rows_{0};
};

/// The motion file beside a run's CSV: run.csv -> run.mot (any other name
/// gains ".mot").
std::string motionPathBeside(const std::string& csv_path);

}  // namespace ehtm

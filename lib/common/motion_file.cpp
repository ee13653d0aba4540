#include "common/motion_file.h"

#include <stdexcept>

namespace ehtm {

namespace {
constexpr int kRowsFieldWidth = 20;  // holds any long
}  // namespace

MotionFile::MotionFile(const std::string& path, const std::string& name,
                       const std::vector<std::string>& coordinates)
    : file_(path), columns_(coordinates.size()) {
  std::ostream& out = file_.stream();
  out << name << "\nversion=1\nnRows=";
  rows_field_ = out.tellp();
  out << std::string(kRowsFieldWidth, ' ') << "\nnColumns=" << columns_ + 1
      << "\ninDegrees=yes\nendheader\ntime";
  for (const std::string& c : coordinates) out << '\t' << c;
  out << '\n';
}

void MotionFile::row(double t, const std::vector<double>& values) {
  if (values.size() != columns_)
    throw std::logic_error("MotionFile: a row of the wrong width");
  std::ostream& out = file_.stream();
  out << t;
  for (double v : values) out << '\t' << v;
  out << '\n';
  ++rows_;
}

void MotionFile::commit() {
  std::ostream& out = file_.stream();
  out.seekp(rows_field_);
  out << rows_;
  file_.commit();
}

std::string motionPathBeside(const std::string& csv_path) {
  const std::string csv = ".csv";
  if (csv_path.size() > csv.size() &&
      csv_path.compare(csv_path.size() - csv.size(), csv.size(), csv) == 0)
    return csv_path.substr(0, csv_path.size() - csv.size()) + ".mot";
  return csv_path + ".mot";
}

}  // namespace ehtm

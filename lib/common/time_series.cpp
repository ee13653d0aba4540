#include "common/time_series.h"

#include "common/output_file.h"

namespace ehtm {

namespace {

void writeRows(const TimeSeries& series, const std::string& first_column,
               const char* separator, std::ostream& out) {
  out << first_column;
  for (std::size_t i = 1; i < series.columns.size(); ++i)
    out << separator << series.columns[i];
  out << "\n";
  for (const auto& r : series.rows) {
    for (std::size_t i = 0; i < r.size(); ++i) out << (i ? separator : "") << r[i];
    out << "\n";
  }
}

}  // namespace

void writeCsv(const TimeSeries& series, const std::string& path) {
  OutputFile file(path);
  writeRows(series, series.columns.front(), ",", file.stream());
  file.commit();
}

void writeSto(const TimeSeries& series, const std::string& name,
              const std::string& path) {
  OutputFile file(path);
  file.stream() << name << "\nversion=1\nnRows=" << series.rows.size()
                << "\nnColumns=" << series.columns.size()
                << "\ninDegrees=yes\nendheader\n";
  writeRows(series, "time", "\t", file.stream());
  file.commit();
}

}  // namespace ehtm

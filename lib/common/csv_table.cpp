#include "common/csv_table.h"

#include <sstream>

#include "common/field_table.h"
#include "common/input_error.h"
#include "common/input_file.h"

namespace ehtm {

namespace {

std::vector<std::string> cells(const std::string& line) {
  std::vector<std::string> out;
  std::size_t start = 0;
  while (true) {
    const std::size_t comma = line.find(',', start);
    out.push_back(line.substr(start, comma - start));
    if (comma == std::string::npos) return out;
    start = comma + 1;
  }
}

std::string joined(const std::vector<std::string>& names) {
  std::string out;
  for (const std::string& n : names) out += (out.empty() ? "" : ", ") + n;
  return out;
}

}  // namespace

std::size_t CsvTable::column(const std::string& name, const std::string& context) const {
  for (std::size_t i = 0; i < columns.size(); ++i) {
    if (columns[i] == name) return i;
  }
  throw InputError(context + ": no column '" + name + "' (columns: " + joined(columns) +
                   ")");
}

CsvTable parseCsvTable(const std::string& text, const std::string& context) {
  std::istringstream in(text);
  std::string line;
  CsvTable table;
  int row = 0;
  while (std::getline(in, line)) {
    ++row;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (line.empty()) continue;
    std::vector<std::string> c = cells(line);
    if (table.columns.empty()) {
      table.columns = std::move(c);
      continue;
    }
    if (c.size() != table.columns.size()) {
      throw InputError(context + ": row " + std::to_string(row) + " has " +
                       std::to_string(c.size()) + " cells, the header " +
                       std::to_string(table.columns.size()));
    }
    table.rows.push_back(std::move(c));
  }
  if (table.columns.empty()) throw InputError(context + ": no header (an empty file)");
  return table;
}

CsvTable readCsvTable(const std::string& path) {
  return parseCsvTable(readInputFile(path), path);
}

TimeSeries readTimeSeriesCsv(const std::string& path) {
  const CsvTable table = readCsvTable(path);
  if (table.columns.front() != "t") {
    throw InputError(path + ": the first column must be 't' [s], got '" +
                     table.columns.front() + "'");
  }
  TimeSeries series{table.columns, {}};
  series.rows.reserve(table.rows.size());
  for (std::size_t r = 0; r < table.rows.size(); ++r) {
    std::vector<double> values;
    values.reserve(table.columns.size());
    for (std::size_t c = 0; c < table.columns.size(); ++c) {
      values.push_back(parseFiniteNumber(
          table.rows[r][c],
          path + ": data row " + std::to_string(r + 1) + ", column " + table.columns[c]));
    }
    if (!series.rows.empty() && !(values[0] > series.rows.back()[0])) {
      throw InputError(path + ": data row " + std::to_string(r + 1) +
                       ": t must increase, got " + formatNumber(values[0]) + " after " +
                       formatNumber(series.rows.back()[0]));
    }
    series.rows.push_back(std::move(values));
  }
  if (series.rows.empty()) throw InputError(path + ": no data rows");
  return series;
}

}  // namespace ehtm

#pragma once
// CSV files as this program writes them (a header, then rows of plain cells:
// no quotes, no commas inside a cell) read back: as text cells, or as a time
// series of finite numbers. Every file passes the input gate
// (common/input_file.h); errors name the file, the row and the column.

#include <string>
#include <vector>

#include "common/time_series.h"

namespace ehtm {

struct CsvTable {
  std::vector<std::string> columns;
  std::vector<std::vector<std::string>> rows;  ///< each as long as columns

  /// The column's index; InputError naming `context` and the columns if absent.
  std::size_t column(const std::string& name, const std::string& context) const;
};

/// The text's header and rows (blank lines skipped, a trailing '\r' dropped).
/// InputError naming `context` if a row's cell count differs from the header's.
CsvTable parseCsvTable(const std::string& text, const std::string& context);
CsvTable readCsvTable(const std::string& path);

/// A CSV whose first column is t [s] (increasing) and every cell a finite
/// number, as writeCsv writes it.
TimeSeries readTimeSeriesCsv(const std::string& path);

}  // namespace ehtm

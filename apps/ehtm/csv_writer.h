#pragma once
// A CSV file written row by row; a run that fails part way ends by an
// exception, and the destructor closes the file with every row written. Numbers carry 10
// significant digits.

#include <cstdio>
#include <string>
#include <vector>

namespace ehtm::cli {

class CsvWriter {
 public:
  /// InputError naming the path if it cannot be opened.
  CsvWriter(const std::string& path, const std::string& header);
  ~CsvWriter();
  CsvWriter(const CsvWriter&) = delete;
  CsvWriter& operator=(const CsvWriter&) = delete;

  void row(const std::vector<double>& values);
  const std::string& path() const { return path_; }

 private:
  std::string path_;
  std::FILE* file_;
};

}  // namespace ehtm::cli

#include "ehtm/csv_writer.h"

#include "common/input_error.h"

namespace ehtm::cli {

CsvWriter::CsvWriter(const std::string& path, const std::string& header)
    : path_(path), file_(std::fopen(path.c_str(), "w")) {
  if (file_ == nullptr) throw InputError(path + ": cannot open the file for writing");
  std::fprintf(file_, "%s\n", header.c_str());
}

CsvWriter::~CsvWriter() {
  std::fclose(file_);
}

void CsvWriter::row(const std::vector<double>& values) {
  for (std::size_t i = 0; i < values.size(); ++i) {
    std::fprintf(file_, i == 0 ? "%.10g" : ",%.10g", values[i]);
  }
  std::fputc('\n', file_);
}

}  // namespace ehtm::cli

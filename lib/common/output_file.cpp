#include "common/output_file.h"

#include <sys/stat.h>

#include <cerrno>
#include <cstdio>
#include <cstring>

#include "common/input_error.h"

namespace ehtm {

OutputFile::OutputFile(std::string path)
    : path_(std::move(path)), part_(path_ + ".part") {
  out_.open(part_);
  if (!out_) {
    throw InputError(path_ + ": cannot open the file for writing (" +
                     std::strerror(errno) + ")");
  }
  out_.precision(10);
}

OutputFile::~OutputFile() {
  if (!committed_) {
    out_.close();
    std::remove(part_.c_str());
  }
}

void OutputFile::commit() {
  out_.close();
  if (out_.fail() || std::rename(part_.c_str(), path_.c_str()) != 0) {
    throw InputError(path_ + ": could not be written completely (" +
                     std::strerror(errno) + ")");
  }
  committed_ = true;
}

CsvFile::CsvFile(const std::string& path, const std::vector<std::string>& columns)
    : file_(path) {
  for (std::size_t i = 0; i < columns.size(); ++i)
    file_.stream() << (i ? "," : "") << columns[i];
  file_.stream() << "\n";
}

void CsvFile::row(const std::vector<double>& values) {
  std::ostream& out = file_.stream();
  for (std::size_t i = 0; i < values.size(); ++i) out << (i ? "," : "") << values[i];
  out << "\n";
}

void writeTextFile(const std::string& path, const std::string& text) {
  OutputFile file(path);
  file.stream() << text;
  file.commit();
}

void checkWritable(const std::string& path) {
  OutputFile probe(path);
}

void makeOutputFolder(const std::string& dir) {
  if (::mkdir(dir.c_str(), 0755) != 0 && errno != EEXIST) {
    throw InputError(dir + ": cannot create the output folder (" + std::strerror(errno) +
                     ")");
  }
  struct stat st {};
  if (::stat(dir.c_str(), &st) != 0 || !S_ISDIR(st.st_mode)) {
    throw InputError(dir + ": is not a folder");
  }
  OutputFile probe(dir + "/.ehtm_write_check");  // throws naming the folder's file
}

}  // namespace ehtm

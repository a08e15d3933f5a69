#include "host/common/csv_writer.hpp"

#include <stdexcept>

namespace walkreach::host {

CsvWriter::CsvWriter(const std::string& path, const std::vector<std::string>& columns,
                     const std::vector<std::string>& preamble)
    : path_(path), columns_(static_cast<int>(columns.size())) {
  file_ = std::fopen(path.c_str(), "w");
  if (file_ == nullptr) throw std::runtime_error(path + ": cannot open for writing");
  for (const std::string& line : preamble) std::fprintf(file_, "# %s\n", line.c_str());
  for (std::size_t i = 0; i < columns.size(); ++i) std::fprintf(file_, "%s%s", i ? "," : "", columns[i].c_str());
  std::fputc('\n', file_);
}

CsvWriter::~CsvWriter() {
  if (file_ != nullptr) std::fclose(file_);
}

void CsvWriter::close() {
  if (file_ == nullptr) return;
  const bool failed = std::ferror(file_) != 0;
  const bool close_failed = std::fclose(file_) != 0;
  file_ = nullptr;
  if (failed || close_failed) throw std::runtime_error(path_ + ": write failed");
}

void CsvWriter::separator() {
  if (file_ == nullptr) throw std::runtime_error(path_ + ": written after close()");
  if (in_row_++ > 0) std::fputc(',', file_);
}

CsvWriter& CsvWriter::cell(double v) {
  separator();
  std::fprintf(file_, "%.17g", v);
  return *this;
}

CsvWriter& CsvWriter::cell(long long v) {
  separator();
  std::fprintf(file_, "%lld", v);
  return *this;
}

CsvWriter& CsvWriter::cell(const std::string& text) {
  if (text.find_first_of(",\"\n\r") != std::string::npos)
    throw std::runtime_error(path_ + ": a cell may not hold a comma, quote or newline: " + text);
  separator();
  std::fputs(text.c_str(), file_);
  return *this;
}

CsvWriter& CsvWriter::cells(std::initializer_list<double> values) {
  for (double v : values) cell(v);
  return *this;
}

void CsvWriter::end_row() {
  if (file_ == nullptr) throw std::runtime_error(path_ + ": written after close()");
  if (in_row_ != columns_)
    throw std::runtime_error(path_ + ": row with " + std::to_string(in_row_) + " cells, header has " +
                             std::to_string(columns_));
  std::fputc('\n', file_);
  in_row_ = 0;
}

}  // namespace walkreach::host

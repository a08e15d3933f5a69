// CSV the host tools write: one header line, then rows; every double is written
// round-trip exact (%.17g: reading it back gives the same double), so a file can be
// compared to a run bit for bit (docs/host.md "Files the tools write").
#pragma once

#include <cstdio>
#include <initializer_list>
#include <string>
#include <vector>

namespace walkreach::host {

class CsvWriter {
 public:
  // Opens `path`, writes each preamble line as a "# " comment, then the header. Throws
  // std::runtime_error naming the file.
  CsvWriter(const std::string& path, const std::vector<std::string>& columns,
            const std::vector<std::string>& preamble = {});
  ~CsvWriter();
  CsvWriter(const CsvWriter&) = delete;
  CsvWriter& operator=(const CsvWriter&) = delete;

  // Cells of the current row, in column order; end_row() closes it.
  CsvWriter& cell(double v);
  CsvWriter& cell(long long v);
  CsvWriter& cell(int v) { return cell(static_cast<long long>(v)); }
  CsvWriter& cell(const std::string& text);  // written as is: no comma, quote or newline allowed
  CsvWriter& cells(std::initializer_list<double> values);
  void end_row();
  // Flushes and closes the file (before another program reads it); the destructor does
  // the same. Throws std::runtime_error naming the file when the data did not reach it.
  void close();

  int columns() const { return columns_; }

 private:
  void separator();
  std::FILE* file_ = nullptr;
  std::string path_;
  int columns_ = 0;
  int in_row_ = 0;
};

}  // namespace walkreach::host

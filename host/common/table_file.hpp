// Host-side table files: read whole, write atomically (temporary file, fsync, rename, as
// CANopenLinux stores parameters), and validate with the firmware's own parser.
#pragma once

#include <cstdint>
#include <stdexcept>
#include <string>
#include <vector>

#include "firmware/tables/table.hpp"

namespace walkreach::host {

// Thrown with a one-line message naming the file and what is wrong.
struct TableFileError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

std::vector<std::uint8_t> read_file(const std::string& path);
// Reads a table file: the whole file must be exactly one table. A slot may carry padding
// after the table's declared end; a file given to a tool may not, so bytes after the
// declared total size are refused (TableFileError naming how many). Other defects are
// left to the parser of the caller (TableView::parse), which names them.
std::vector<std::uint8_t> read_table_file(const std::string& path);
// Writes via PATH.tmp + fsync + rename + fsync of the directory.
void write_file_atomic(const std::string& path, const std::vector<std::uint8_t>& bytes);

// Builds a table image with the firmware writer into a fresh buffer.
class TableBuilder {
 public:
  TableBuilder();
  void add_f64(std::uint16_t id, const std::vector<double>& values, std::uint32_t columns = 1);
  void add_i32(std::uint16_t id, const std::vector<std::int32_t>& values, std::uint32_t columns = 1);
  void add_u32(std::uint16_t id, const std::vector<std::uint32_t>& values, std::uint32_t columns = 1);
  void add_u8(std::uint16_t id, const std::vector<std::uint8_t>& values, std::uint32_t columns = 1);
  std::vector<std::uint8_t> finish(tables::TableKind kind, std::uint16_t kind_version, std::uint64_t model_hash,
                                   const std::string& label);

 private:
  void check(tables::TableStatus status, std::uint16_t id);
  std::vector<std::uint8_t> buffer_;
  tables::TableWriter writer_;
};

// Kind-specific printer for `walkreach table check`: prints what the table holds and
// validates its content; returns false (after printing why) if the content is invalid.
using TableDescriber = bool (*)(const tables::TableView& view, std::string& error);
[[nodiscard]] bool register_table_describer(tables::TableKind kind, TableDescriber describer);
TableDescriber table_describer(tables::TableKind kind);

}  // namespace walkreach::host

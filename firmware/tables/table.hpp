// The table container: one binary format for every table the firmware loads (model,
// primitives, preview-control gains, ...). docs/tables.md documents
// the byte layout. Parsed in place and validated before use; nothing is copied and
// nothing is allocated.
//
// Layout (little-endian):
//   TableHeader (64 bytes) | SectionEntry[section_count] (16 bytes each) |
//   section data, each section 8-byte aligned | CRC-32 of all preceding bytes (4 bytes)
#pragma once

#include <cstddef>
#include <cstdint>

#include "firmware/common/capacity.hpp"

namespace walkreach::tables {

inline constexpr std::uint8_t kMagic[8] = {'W', 'A', 'L', 'K', 'R', 'C', 'H', 0};
inline constexpr std::uint16_t kFormatVersion = 1;
inline constexpr std::size_t kHeaderBytes = 64;
inline constexpr std::size_t kSectionEntryBytes = 16;
inline constexpr std::size_t kCrcBytes = 4;
inline constexpr std::size_t kLabelBytes = 24;

// What a table holds. Numbers are stable; never reuse one.
enum class TableKind : std::uint16_t {
  any = 0,  // only as the `expected` argument of parse(): accept every kind
  model = 1,
  primitives = 2,
  preview_gains = 3,
  wpg = 4,
};
const char* name(TableKind kind);

enum class ElementType : std::uint8_t { u8 = 1, i32 = 2, u32 = 3, f64 = 4 };
const char* name(ElementType type);
std::size_t element_bytes(ElementType type);  // 0 for an unknown type

// Why a table was refused. Names are stable (logs, status frames, CLI messages).
enum class [[nodiscard]] TableStatus : std::uint8_t {
  ok = 0,
  too_small = 1,            // shorter than an empty table
  too_large = 2,            // above capacity::kMaxTableBytes
  bad_magic = 3,
  unsupported_version = 4,  // container format version
  truncated = 5,            // header says more bytes than were given
  crc_mismatch = 6,
  too_many_sections = 7,
  bad_section = 8,          // offset, alignment, size, type or shape out of bounds
  duplicate_section = 9,
  non_finite_value = 10,    // a NaN or infinity in an f64 section
  wrong_kind = 11,
  wrong_kind_version = 12,
  model_hash_mismatch = 13,  // made for another robot model
  missing_section = 14,
  section_shape = 15,        // a section has the wrong type or element count
  buffer_full = 16,          // writer: output buffer too small
  value_out_of_range = 17,   // a value is outside what its field allows
};
const char* name(TableStatus status);
const char* describe(TableStatus status);  // one human sentence

struct TableHeader {
  std::uint16_t format_version;
  TableKind kind;
  std::uint16_t kind_version;  // layout version of this kind's sections
  std::uint16_t section_count;
  std::uint32_t total_size;    // [bytes] whole image, CRC included
  std::uint32_t flags;
  std::uint64_t model_hash;    // robot model the table was made for (for kind model: itself)
  std::uint64_t content_hash;  // FNV-1a 64 of the section data region
  char label[kLabelBytes];     // free text, NUL padded (e.g. "hrp2-approx v1")
};

// One section, viewed in place. Element accessors copy through memcpy, so the image need
// not be aligned in memory.
struct TableSection {
  std::uint16_t id = 0;
  ElementType type = ElementType::u8;
  std::uint32_t count = 0;    // elements
  std::uint32_t columns = 1;  // row-major matrix of count/columns rows; 1 for a vector
  const std::uint8_t* data = nullptr;

  std::uint32_t rows() const { return columns ? count / columns : 0; }
  double f64(std::uint32_t i) const;
  std::int32_t i32(std::uint32_t i) const;
  std::uint32_t u32(std::uint32_t i) const;
  std::uint8_t u8(std::uint32_t i) const { return data[i]; }
  // Copies n f64 elements starting at `first` into out.
  void copy_f64(double* out, std::uint32_t n, std::uint32_t first = 0) const;
};

struct TableExpectation {
  TableKind kind = TableKind::any;
  std::uint16_t kind_version = 0;  // 0: any
  bool check_model_hash = false;
  std::uint64_t model_hash = 0;
};

class TableView {
 public:
  // Validates the image (magic, version, sizes against capacities, CRC, directory, every
  // f64 finite, then kind / kind version / model hash against `expected`). On failure the
  // view stays empty and the status says why.
  TableStatus parse(const std::uint8_t* image, std::size_t size, const TableExpectation& expected = {});

  bool valid() const { return valid_; }
  const TableHeader& header() const { return header_; }
  int section_count() const { return valid_ ? header_.section_count : 0; }
  const TableSection& section(int index) const { return sections_[index]; }

  // Finds section `id` with the given type; `count` (if non-zero) must match exactly.
  TableStatus find(std::uint16_t id, ElementType type, std::uint32_t count, TableSection& out) const;

 private:
  bool valid_ = false;
  TableHeader header_{};
  TableSection sections_[capacity::kMaxTableSections];
};

// Writes a table into a caller-provided buffer; no allocation. Usage: add sections, then
// finish(). Section data is staged after a directory of maximal size and moved down in
// finish(), so sections can be added in any order.
class TableWriter {
 public:
  TableWriter(std::uint8_t* buffer, std::size_t capacity_bytes);

  TableStatus add(std::uint16_t id, ElementType type, const void* elements, std::uint32_t count,
                  std::uint32_t columns = 1);
  TableStatus add_f64(std::uint16_t id, const double* values, std::uint32_t count, std::uint32_t columns = 1) {
    return add(id, ElementType::f64, values, count, columns);
  }
  // Completes the image: directory, header, CRC. `out_size` receives the image size.
  // For kind model, pass model_hash = 0: the model hash is then the content hash.
  TableStatus finish(TableKind kind, std::uint16_t kind_version, std::uint64_t model_hash, const char* label,
                     std::size_t& out_size);

 private:
  std::uint8_t* buffer_;
  std::size_t capacity_;
  std::size_t data_end_;  // staging cursor
  int section_count_ = 0;
  TableStatus error_ = TableStatus::ok;
  struct Entry {
    std::uint16_t id;
    ElementType type;
    std::uint32_t count;
    std::uint32_t columns;
    std::uint32_t offset;  // staging offset
  } entries_[capacity::kMaxTableSections];
};

}  // namespace walkreach::tables

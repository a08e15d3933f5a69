#include "firmware/tables/table.hpp"

#include <cmath>
#include <cstring>

#include "firmware/common/checksum.hpp"

namespace walkreach::tables {
namespace {

static_assert(sizeof(double) == 8, "tables store IEEE-754 binary64");

// The firmware targets are little-endian (aarch64 Linux, Cortex-M/R); tables are stored
// little-endian and read with memcpy.
#if defined(__BYTE_ORDER__) && __BYTE_ORDER__ != __ORDER_LITTLE_ENDIAN__
#error "walkreach tables assume a little-endian target"
#endif

template <typename T>
T load(const std::uint8_t* p) {
  T v;
  std::memcpy(&v, p, sizeof(T));
  return v;
}
template <typename T>
void store(std::uint8_t* p, T v) {
  std::memcpy(p, &v, sizeof(T));
}

constexpr std::size_t kFixedOverhead = kHeaderBytes + kCrcBytes;
constexpr std::size_t align8(std::size_t n) { return (n + 7u) & ~static_cast<std::size_t>(7u); }

}  // namespace

const char* name(TableKind kind) {
  switch (kind) {
    case TableKind::any: return "any";
    case TableKind::model: return "model";
    case TableKind::primitives: return "primitives";
    case TableKind::preview_gains: return "preview_gains";
    case TableKind::wpg: return "wpg";
  }
  return "unknown";
}

const char* name(ElementType type) {
  switch (type) {
    case ElementType::u8: return "u8";
    case ElementType::i32: return "i32";
    case ElementType::u32: return "u32";
    case ElementType::f64: return "f64";
  }
  return "unknown";
}

std::size_t element_bytes(ElementType type) {
  switch (type) {
    case ElementType::u8: return 1;
    case ElementType::i32:
    case ElementType::u32: return 4;
    case ElementType::f64: return 8;
  }
  return 0;
}

const char* name(TableStatus status) {
  switch (status) {
    case TableStatus::ok: return "ok";
    case TableStatus::too_small: return "too_small";
    case TableStatus::too_large: return "too_large";
    case TableStatus::bad_magic: return "bad_magic";
    case TableStatus::unsupported_version: return "unsupported_version";
    case TableStatus::truncated: return "truncated";
    case TableStatus::crc_mismatch: return "crc_mismatch";
    case TableStatus::too_many_sections: return "too_many_sections";
    case TableStatus::bad_section: return "bad_section";
    case TableStatus::duplicate_section: return "duplicate_section";
    case TableStatus::non_finite_value: return "non_finite_value";
    case TableStatus::wrong_kind: return "wrong_kind";
    case TableStatus::wrong_kind_version: return "wrong_kind_version";
    case TableStatus::model_hash_mismatch: return "model_hash_mismatch";
    case TableStatus::missing_section: return "missing_section";
    case TableStatus::section_shape: return "section_shape";
    case TableStatus::buffer_full: return "buffer_full";
    case TableStatus::value_out_of_range: return "value_out_of_range";
  }
  return "unknown";
}

const char* describe(TableStatus status) {
  switch (status) {
    case TableStatus::ok: return "table is valid";
    case TableStatus::too_small: return "image is shorter than a table header";
    case TableStatus::too_large: return "image is larger than the firmware table capacity";
    case TableStatus::bad_magic: return "not a walkreach table (bad magic)";
    case TableStatus::unsupported_version: return "unsupported container format version";
    case TableStatus::truncated: return "image is truncated (header declares more bytes)";
    case TableStatus::crc_mismatch: return "CRC-32 mismatch: image is corrupted";
    case TableStatus::too_many_sections: return "more sections than the firmware capacity";
    case TableStatus::bad_section: return "a section's offset, size, type or shape is out of bounds";
    case TableStatus::duplicate_section: return "two sections share an id";
    case TableStatus::non_finite_value: return "a floating-point value is NaN or infinite";
    case TableStatus::wrong_kind: return "table holds another kind of content";
    case TableStatus::wrong_kind_version: return "unsupported layout version for this kind";
    case TableStatus::model_hash_mismatch: return "table was made for another robot model";
    case TableStatus::missing_section: return "a required section is missing";
    case TableStatus::section_shape: return "a section has the wrong type or element count";
    case TableStatus::buffer_full: return "output buffer too small";
    case TableStatus::value_out_of_range: return "a value is outside its allowed range";
  }
  return "unknown status";
}

double TableSection::f64(std::uint32_t i) const { return load<double>(data + 8u * i); }
std::int32_t TableSection::i32(std::uint32_t i) const { return load<std::int32_t>(data + 4u * i); }
std::uint32_t TableSection::u32(std::uint32_t i) const { return load<std::uint32_t>(data + 4u * i); }
void TableSection::copy_f64(double* out, std::uint32_t n, std::uint32_t first) const {
  std::memcpy(out, data + 8u * first, 8u * n);
}

TableStatus TableView::parse(const std::uint8_t* image, std::size_t size, const TableExpectation& expected) {
  valid_ = false;
  if (image == nullptr || size < kFixedOverhead) return TableStatus::too_small;
  if (std::memcmp(image, kMagic, sizeof kMagic) != 0) return TableStatus::bad_magic;

  TableHeader h{};
  h.format_version = load<std::uint16_t>(image + 8);
  h.kind = static_cast<TableKind>(load<std::uint16_t>(image + 10));
  h.kind_version = load<std::uint16_t>(image + 12);
  h.section_count = load<std::uint16_t>(image + 14);
  h.total_size = load<std::uint32_t>(image + 16);
  h.flags = load<std::uint32_t>(image + 20);
  h.model_hash = load<std::uint64_t>(image + 24);
  h.content_hash = load<std::uint64_t>(image + 32);
  std::memcpy(h.label, image + 40, kLabelBytes);
  h.label[kLabelBytes - 1] = '\0';

  if (h.format_version != kFormatVersion) return TableStatus::unsupported_version;
  if (h.total_size > capacity::kMaxTableBytes) return TableStatus::too_large;
  if (h.total_size < kFixedOverhead) return TableStatus::too_small;
  if (h.total_size > size) return TableStatus::truncated;
  const std::size_t crc_at = h.total_size - kCrcBytes;
  if (crc32(image, crc_at) != load<std::uint32_t>(image + crc_at)) return TableStatus::crc_mismatch;
  if (h.section_count > capacity::kMaxTableSections) return TableStatus::too_many_sections;

  const std::size_t directory_end = kHeaderBytes + kSectionEntryBytes * h.section_count;
  if (directory_end > crc_at) return TableStatus::bad_section;
  const std::size_t data_begin = align8(directory_end);
  if (h.content_hash != fnv1a64(image + data_begin, crc_at > data_begin ? crc_at - data_begin : 0))
    return TableStatus::crc_mismatch;

  std::size_t previous_end = data_begin;  // sections are stored in directory order
  for (int i = 0; i < h.section_count; ++i) {
    const std::uint8_t* e = image + kHeaderBytes + kSectionEntryBytes * static_cast<std::size_t>(i);
    TableSection s;
    s.id = load<std::uint16_t>(e + 0);
    s.type = static_cast<ElementType>(e[2]);
    s.count = load<std::uint32_t>(e + 4);
    const std::uint32_t offset = load<std::uint32_t>(e + 8);
    s.columns = load<std::uint32_t>(e + 12);
    const std::size_t bytes = element_bytes(s.type);
    if (bytes == 0 || e[3] != 0 || s.columns == 0 || s.count % s.columns != 0) return TableStatus::bad_section;
    if (offset % 8u != 0 || offset < previous_end || offset > crc_at) return TableStatus::bad_section;
    if (s.count > (crc_at - offset) / bytes) return TableStatus::bad_section;
    for (int j = 0; j < i; ++j)
      if (sections_[j].id == s.id) return TableStatus::duplicate_section;
    s.data = image + offset;
    if (s.type == ElementType::f64)
      for (std::uint32_t k = 0; k < s.count; ++k)
        if (!std::isfinite(s.f64(k))) return TableStatus::non_finite_value;
    previous_end = offset + bytes * s.count;
    sections_[i] = s;
  }

  if (expected.kind != TableKind::any && h.kind != expected.kind) return TableStatus::wrong_kind;
  if (expected.kind_version != 0 && h.kind_version != expected.kind_version) return TableStatus::wrong_kind_version;
  if (expected.check_model_hash && h.model_hash != expected.model_hash) return TableStatus::model_hash_mismatch;

  header_ = h;
  valid_ = true;
  return TableStatus::ok;
}

TableStatus TableView::find(std::uint16_t id, ElementType type, std::uint32_t count, TableSection& out) const {
  for (int i = 0; i < section_count(); ++i) {
    if (sections_[i].id != id) continue;
    if (sections_[i].type != type || (count != 0 && sections_[i].count != count)) return TableStatus::section_shape;
    out = sections_[i];
    return TableStatus::ok;
  }
  return TableStatus::missing_section;
}

TableWriter::TableWriter(std::uint8_t* buffer, std::size_t capacity_bytes)
    : buffer_(buffer),
      capacity_(capacity_bytes < capacity::kMaxTableBytes ? capacity_bytes : capacity::kMaxTableBytes),
      data_end_(align8(kHeaderBytes + kSectionEntryBytes * capacity::kMaxTableSections)) {
  if (buffer_ == nullptr || capacity_ < data_end_ + kCrcBytes) error_ = TableStatus::buffer_full;
}

TableStatus TableWriter::add(std::uint16_t id, ElementType type, const void* elements, std::uint32_t count,
                             std::uint32_t columns) {
  if (error_ != TableStatus::ok) return error_;
  const std::size_t bytes = element_bytes(type);
  if (bytes == 0 || columns == 0 || count % columns != 0 || (count > 0 && elements == nullptr))
    return error_ = TableStatus::bad_section;
  if (section_count_ >= capacity::kMaxTableSections) return error_ = TableStatus::too_many_sections;
  for (int j = 0; j < section_count_; ++j)
    if (entries_[j].id == id) return error_ = TableStatus::duplicate_section;
  if (type == ElementType::f64)
    for (std::uint32_t k = 0; k < count; ++k) {
      double v;
      std::memcpy(&v, static_cast<const std::uint8_t*>(elements) + 8u * k, 8);
      if (!std::isfinite(v)) return error_ = TableStatus::non_finite_value;
    }
  const std::size_t size = bytes * count;
  if (data_end_ + size + kCrcBytes > capacity_) return error_ = TableStatus::buffer_full;
  if (size > 0) std::memcpy(buffer_ + data_end_, elements, size);
  entries_[section_count_++] = Entry{id, type, count, columns, static_cast<std::uint32_t>(data_end_)};
  data_end_ = align8(data_end_ + size);
  return TableStatus::ok;
}

TableStatus TableWriter::finish(TableKind kind, std::uint16_t kind_version, std::uint64_t model_hash,
                                const char* label, std::size_t& out_size) {
  out_size = 0;
  if (error_ != TableStatus::ok) return error_;
  const std::size_t staged_begin = align8(kHeaderBytes + kSectionEntryBytes * capacity::kMaxTableSections);
  const std::size_t data_begin = align8(kHeaderBytes + kSectionEntryBytes * static_cast<std::size_t>(section_count_));
  const std::size_t shift = staged_begin - data_begin;
  const std::size_t data_bytes = data_end_ - staged_begin;
  std::memmove(buffer_ + data_begin, buffer_ + staged_begin, data_bytes);
  std::memset(buffer_, 0, data_begin);

  for (int i = 0; i < section_count_; ++i) {
    std::uint8_t* e = buffer_ + kHeaderBytes + kSectionEntryBytes * static_cast<std::size_t>(i);
    store<std::uint16_t>(e + 0, entries_[i].id);
    e[2] = static_cast<std::uint8_t>(entries_[i].type);
    e[3] = 0;
    store<std::uint32_t>(e + 4, entries_[i].count);
    store<std::uint32_t>(e + 8, static_cast<std::uint32_t>(entries_[i].offset - shift));
    store<std::uint32_t>(e + 12, entries_[i].columns);
  }
  const std::size_t crc_at = data_begin + data_bytes;
  const std::uint64_t content_hash = fnv1a64(buffer_ + data_begin, data_bytes);
  std::memcpy(buffer_, kMagic, sizeof kMagic);
  store<std::uint16_t>(buffer_ + 8, kFormatVersion);
  store<std::uint16_t>(buffer_ + 10, static_cast<std::uint16_t>(kind));
  store<std::uint16_t>(buffer_ + 12, kind_version);
  store<std::uint16_t>(buffer_ + 14, static_cast<std::uint16_t>(section_count_));
  store<std::uint32_t>(buffer_ + 16, static_cast<std::uint32_t>(crc_at + kCrcBytes));
  store<std::uint32_t>(buffer_ + 20, 0u);
  store<std::uint64_t>(buffer_ + 24, (kind == TableKind::model && model_hash == 0) ? content_hash : model_hash);
  store<std::uint64_t>(buffer_ + 32, content_hash);
  if (label != nullptr) {
    std::size_t n = 0;
    while (n + 1 < kLabelBytes && label[n] != '\0') ++n;
    std::memcpy(buffer_ + 40, label, n);
  }
  store<std::uint32_t>(buffer_ + crc_at, crc32(buffer_, crc_at));
  out_size = crc_at + kCrcBytes;
  error_ = TableStatus::buffer_full;  // a writer produces one image
  return TableStatus::ok;
}

}  // namespace walkreach::tables

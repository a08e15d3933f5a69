#include "firmware/tables/table.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <limits>
#include <random>
#include <vector>

#include "firmware/common/checksum.hpp"

namespace walkreach::tables {
namespace {

std::vector<std::uint8_t> sample_table(TableKind kind = TableKind::primitives, std::uint64_t model_hash = 0x1234) {
  std::vector<std::uint8_t> buffer(capacity::kMaxTableBytes);
  TableWriter w(buffer.data(), buffer.size());
  const double matrix[6] = {1.0, -2.5, 3.25, 4.0, 5.0, 6.0};
  const std::int32_t ints[3] = {-7, 0, 42};
  const std::uint8_t bytes[5] = {1, 2, 3, 4, 5};
  EXPECT_EQ(w.add(7, ElementType::u8, bytes, 5), TableStatus::ok);  // odd size: next is padded
  EXPECT_EQ(w.add_f64(1, matrix, 6, 3), TableStatus::ok);
  EXPECT_EQ(w.add(2, ElementType::i32, ints, 3), TableStatus::ok);
  std::size_t size = 0;
  EXPECT_EQ(w.finish(kind, 3, model_hash, "unit test", size), TableStatus::ok);
  buffer.resize(size);
  return buffer;
}

// Rewrites the CRC trailer (and content hash) so a test can reach checks behind the CRC.
void reseal(std::vector<std::uint8_t>& t) {
  std::uint32_t total;
  std::memcpy(&total, t.data() + 16, 4);
  std::uint16_t sections;
  std::memcpy(&sections, t.data() + 14, 2);
  const std::size_t data_begin = (kHeaderBytes + kSectionEntryBytes * sections + 7) & ~std::size_t{7};
  const std::uint64_t content = fnv1a64(t.data() + data_begin, total - kCrcBytes - data_begin);
  std::memcpy(t.data() + 32, &content, 8);
  const std::uint32_t crc = crc32(t.data(), total - kCrcBytes);
  std::memcpy(t.data() + total - kCrcBytes, &crc, 4);
}

TEST(TableContainer, round_trip_preserves_header_and_sections) {
  const auto t = sample_table();
  TableView v;
  ASSERT_EQ(v.parse(t.data(), t.size()), TableStatus::ok);
  EXPECT_EQ(v.header().kind, TableKind::primitives);
  EXPECT_EQ(v.header().kind_version, 3);
  EXPECT_EQ(v.header().model_hash, 0x1234u);
  EXPECT_STREQ(v.header().label, "unit test");
  EXPECT_EQ(v.header().total_size, t.size());
  ASSERT_EQ(v.section_count(), 3);

  TableSection m;
  ASSERT_EQ(v.find(1, ElementType::f64, 6, m), TableStatus::ok);
  EXPECT_EQ(m.rows(), 2u);
  EXPECT_EQ(m.columns, 3u);
  EXPECT_EQ(m.f64(2), 3.25);
  EXPECT_EQ(m.f64(1), -2.5);
  TableSection ints;
  ASSERT_EQ(v.find(2, ElementType::i32, 3, ints), TableStatus::ok);
  EXPECT_EQ(ints.i32(0), -7);
  EXPECT_EQ(ints.i32(2), 42);
  TableSection bytes;
  ASSERT_EQ(v.find(7, ElementType::u8, 0, bytes), TableStatus::ok);
  EXPECT_EQ(bytes.u8(4), 5);
  // every section is 8-byte aligned in the image
  for (int i = 0; i < v.section_count(); ++i)
    EXPECT_EQ((v.section(i).data - t.data()) % 8, 0) << "section " << v.section(i).id;
}

TEST(TableContainer, model_kind_carries_its_content_hash_as_model_hash) {
  const auto t = sample_table(TableKind::model, 0);
  TableView v;
  ASSERT_EQ(v.parse(t.data(), t.size()), TableStatus::ok);
  EXPECT_EQ(v.header().model_hash, v.header().content_hash);
  EXPECT_NE(v.header().model_hash, 0u);
}

TEST(TableContainer, expectations_refuse_wrong_kind_version_and_model) {
  const auto t = sample_table();
  TableView v;
  EXPECT_EQ(v.parse(t.data(), t.size(), {TableKind::model, 0, false, 0}), TableStatus::wrong_kind);
  EXPECT_FALSE(v.valid());
  EXPECT_EQ(v.parse(t.data(), t.size(), {TableKind::primitives, 4, false, 0}), TableStatus::wrong_kind_version);
  EXPECT_EQ(v.parse(t.data(), t.size(), {TableKind::primitives, 3, true, 0x9999}), TableStatus::model_hash_mismatch);
  EXPECT_EQ(v.parse(t.data(), t.size(), {TableKind::primitives, 3, true, 0x1234}), TableStatus::ok);
}

TEST(TableContainer, find_reports_missing_and_misshapen_sections) {
  const auto t = sample_table();
  TableView v;
  ASSERT_EQ(v.parse(t.data(), t.size()), TableStatus::ok);
  TableSection s;
  EXPECT_EQ(v.find(99, ElementType::f64, 0, s), TableStatus::missing_section);
  EXPECT_EQ(v.find(1, ElementType::i32, 0, s), TableStatus::section_shape);
  EXPECT_EQ(v.find(1, ElementType::f64, 5, s), TableStatus::section_shape);
}

TEST(TableContainer, every_truncation_is_refused) {
  const auto t = sample_table();
  TableView v;
  for (std::size_t n = 0; n < t.size(); ++n) {
    const TableStatus s = v.parse(t.data(), n);
    EXPECT_NE(s, TableStatus::ok) << "accepted a table cut at " << n << " bytes";
    EXPECT_FALSE(v.valid());
  }
}

TEST(TableContainer, every_single_bit_flip_is_refused) {
  const auto original = sample_table();
  TableView v;
  for (std::size_t byte = 0; byte < original.size(); ++byte) {
    for (int bit = 0; bit < 8; ++bit) {
      auto t = original;
      t[byte] ^= static_cast<std::uint8_t>(1u << bit);
      EXPECT_NE(v.parse(t.data(), t.size()), TableStatus::ok) << "byte " << byte << " bit " << bit;
    }
  }
}

TEST(TableContainer, refuses_bad_magic_and_version) {
  auto t = sample_table();
  t[0] = 'X';
  TableView v;
  EXPECT_EQ(v.parse(t.data(), t.size()), TableStatus::bad_magic);
  t = sample_table();
  t[8] = 2;
  reseal(t);
  EXPECT_EQ(v.parse(t.data(), t.size()), TableStatus::unsupported_version);
}

TEST(TableContainer, refuses_non_finite_values_even_with_a_valid_crc) {
  auto t = sample_table();
  TableView v;
  ASSERT_EQ(v.parse(t.data(), t.size()), TableStatus::ok);
  TableSection m;
  ASSERT_EQ(v.find(1, ElementType::f64, 6, m), TableStatus::ok);
  const std::size_t offset = static_cast<std::size_t>(m.data - t.data());
  const double nan = std::numeric_limits<double>::quiet_NaN();
  std::memcpy(t.data() + offset + 8, &nan, 8);
  reseal(t);
  EXPECT_EQ(v.parse(t.data(), t.size()), TableStatus::non_finite_value);
}

TEST(TableContainer, refuses_out_of_bounds_and_overlapping_sections_with_a_valid_crc) {
  TableView v;
  // section 1 offset pushed past the image
  auto t = sample_table();
  std::uint32_t huge = 0x7FFFFFF8u;
  std::memcpy(t.data() + kHeaderBytes + kSectionEntryBytes * 1 + 8, &huge, 4);
  reseal(t);
  EXPECT_EQ(v.parse(t.data(), t.size()), TableStatus::bad_section);
  // element count that would read past the image
  t = sample_table();
  std::uint32_t count = 0x40000000u;
  std::memcpy(t.data() + kHeaderBytes + kSectionEntryBytes * 2 + 4, &count, 4);
  reseal(t);
  EXPECT_EQ(v.parse(t.data(), t.size()), TableStatus::bad_section);
  // two sections overlapping: second section's offset moved onto the first
  t = sample_table();
  std::uint32_t first_offset;
  std::memcpy(&first_offset, t.data() + kHeaderBytes + 8, 4);
  std::memcpy(t.data() + kHeaderBytes + kSectionEntryBytes * 1 + 8, &first_offset, 4);
  reseal(t);
  EXPECT_EQ(v.parse(t.data(), t.size()), TableStatus::bad_section);
  // unknown element type
  t = sample_table();
  t[kHeaderBytes + 2] = 9;
  reseal(t);
  EXPECT_EQ(v.parse(t.data(), t.size()), TableStatus::bad_section);
  // duplicate id
  t = sample_table();
  std::uint16_t id = 7;
  std::memcpy(t.data() + kHeaderBytes + kSectionEntryBytes * 2, &id, 2);
  reseal(t);
  EXPECT_EQ(v.parse(t.data(), t.size()), TableStatus::duplicate_section);
}

TEST(TableContainer, writer_refuses_what_the_reader_would_refuse) {
  std::vector<std::uint8_t> buffer(4096);
  TableWriter w(buffer.data(), buffer.size());
  const double bad[2] = {1.0, std::numeric_limits<double>::infinity()};
  EXPECT_EQ(w.add_f64(1, bad, 2), TableStatus::non_finite_value);
  std::size_t size = 1;
  EXPECT_EQ(w.finish(TableKind::wpg, 1, 0, "x", size), TableStatus::non_finite_value);
  EXPECT_EQ(size, 0u);

  TableWriter small(buffer.data(), 1200);
  std::vector<double> many(200, 1.0);
  EXPECT_EQ(small.add_f64(1, many.data(), 200), TableStatus::buffer_full);

  TableWriter dup(buffer.data(), buffer.size());
  const double one = 1.0;
  EXPECT_EQ(dup.add_f64(3, &one, 1), TableStatus::ok);
  EXPECT_EQ(dup.add_f64(3, &one, 1), TableStatus::duplicate_section);
  TableWriter shape(buffer.data(), buffer.size());
  const double six[6] = {};
  EXPECT_EQ(shape.add_f64(3, six, 6, 4), TableStatus::bad_section);
}

TEST(TableContainer, random_images_never_parse_and_never_crash) {
  std::mt19937 rng(7);
  TableView v;
  std::vector<std::uint8_t> t(2048);
  int accepted = 0;
  for (int trial = 0; trial < 2000; ++trial) {
    for (auto& b : t) b = static_cast<std::uint8_t>(rng());
    if (trial % 2 == 0) std::memcpy(t.data(), kMagic, sizeof kMagic);  // get past the magic
    accepted += v.parse(t.data(), rng() % t.size()) == TableStatus::ok;
  }
  EXPECT_EQ(accepted, 0);
}

TEST(TableContainer, every_status_has_a_stable_distinct_name) {
  for (int i = 0; i <= static_cast<int>(TableStatus::value_out_of_range); ++i) {
    const auto s = static_cast<TableStatus>(i);
    EXPECT_STRNE(name(s), "unknown") << i;
    EXPECT_STRNE(describe(s), "unknown status") << i;
    for (int j = 0; j < i; ++j) EXPECT_STRNE(name(s), name(static_cast<TableStatus>(j)));
  }
}

}  // namespace
}  // namespace walkreach::tables

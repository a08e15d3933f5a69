// libFuzzer target: the table container parser must never crash, read out of bounds or
// accept an image whose CRC does not match. Inputs that parse are re-checked: every
// section lies inside the image.
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <cstring>

#include "firmware/common/checksum.hpp"
#include "firmware/tables/table.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace walkreach::tables;
  static TableView view;
  // Half of the inputs get a valid magic and a valid CRC trailer, so the fuzzer reaches the
  // directory checks behind the CRC instead of stopping at it.
  static std::uint8_t image[8192 + 16];
  if (size > 8192) return 0;
  std::memcpy(image, data, size);
  std::size_t n = size;
  if (size >= kHeaderBytes + kCrcBytes && (data[0] & 1u)) {
    std::memcpy(image, kMagic, sizeof kMagic);
    std::uint16_t version = kFormatVersion;
    std::memcpy(image + 8, &version, 2);
    const auto total = static_cast<std::uint32_t>(n);
    std::memcpy(image + 16, &total, 4);
    std::uint16_t sections;
    std::memcpy(&sections, image + 14, 2);
    sections %= 8;
    std::memcpy(image + 14, &sections, 2);
    const std::size_t data_begin = (kHeaderBytes + kSectionEntryBytes * sections + 7) & ~std::size_t{7};
    if (data_begin <= n - kCrcBytes) {
      const std::uint64_t content = walkreach::fnv1a64(image + data_begin, n - kCrcBytes - data_begin);
      std::memcpy(image + 32, &content, 8);
    }
    const std::uint32_t crc = walkreach::crc32(image, n - kCrcBytes);
    std::memcpy(image + n - kCrcBytes, &crc, 4);
  }
  if (view.parse(image, n) == TableStatus::ok) {
    // Accepted: the CRC-32 trailer at the declared end matches the bytes before it.
    const std::uint32_t total = view.header().total_size;
    if (total < kCrcBytes || total > n) std::abort();
    std::uint32_t trailer;
    std::memcpy(&trailer, image + total - kCrcBytes, 4);
    if (walkreach::crc32(image, total - kCrcBytes) != trailer) std::abort();
    for (int i = 0; i < view.section_count(); ++i) {
      const TableSection& s = view.section(i);
      const std::size_t bytes = element_bytes(s.type) * s.count;
      if (s.data < image || s.data + bytes > image + n) std::abort();
      if (s.type == ElementType::f64 && s.count > 0) (void)s.f64(s.count - 1);
    }
  }
  return 0;
}

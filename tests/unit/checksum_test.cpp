#include "firmware/common/checksum.hpp"

#include <gtest/gtest.h>

#include <cstring>

namespace walkreach {

// Published check values: CRC-32/ISO-HDLC of "123456789" is 0xCBF43926; FNV-1a 64 of
// "a" is 0xaf63dc4c8601ec8c and of "" the offset basis.
TEST(Checksum, crc32_matches_published_check_value) {
  const char* s = "123456789";
  EXPECT_EQ(crc32(s, std::strlen(s)), 0xCBF43926u);
  EXPECT_EQ(crc32(nullptr, 0), 0u);
}

TEST(Checksum, crc32_continues_across_chunks) {
  const char* s = "123456789";
  EXPECT_EQ(crc32(s + 4, 5, crc32(s, 4)), 0xCBF43926u);
}

TEST(Checksum, fnv1a64_matches_reference_vectors) {
  EXPECT_EQ(fnv1a64("", 0), 0xcbf29ce484222325ull);
  EXPECT_EQ(fnv1a64("a", 1), 0xaf63dc4c8601ec8cull);
  EXPECT_EQ(fnv1a64("foobar", 6), 0x85944171f73967e8ull);
}

}  // namespace walkreach

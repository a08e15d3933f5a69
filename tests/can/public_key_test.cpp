// walkreach-controller's --public-key (firmware/app/slot_files.hpp load_public_key): the
// 64 zero digits of the all-zero key (a point of order 4), every other small-order point,
// non-canonical and off-curve encodings are refused with the reason; RFC 8032's TEST 1-3
// and TEST 1024 keys are taken, as 64 digits or as a file like `walkreach keygen` writes;
// a file that is not exactly 64 hex digits (a secret key file: 128) is refused.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cstdio>
#include <cstring>
#include <string>

#include "firmware/app/slot_files.hpp"
#include "tests/can/ed25519_vectors.hpp"

namespace walkreach::app {

inline void PrintTo(PublicKeyStatus s, std::ostream* os) { *os << name(s); }

namespace {

using canopen::hex;

PublicKeyStatus load(const std::string& arg, std::uint8_t key[32]) { return load_public_key(arg.c_str(), key); }

std::string write_temp(const std::string& text) {
  char path[] = "/tmp/walkreach_public_key_XXXXXX";
  const int fd = mkstemp(path);
  EXPECT_GE(fd, 0);
  EXPECT_EQ(write(fd, text.data(), text.size()), static_cast<ssize_t>(text.size()));
  close(fd);
  return path;
}

TEST(PublicKey, all_zero_key_is_refused_as_small_order) {
  std::uint8_t key[32];
  EXPECT_EQ(load(std::string(64, '0'), key), PublicKeyStatus::small_order);
  EXPECT_STREQ(name(PublicKeyStatus::small_order), "small_order");
  EXPECT_NE(std::strstr(describe(PublicKeyStatus::small_order), "small order"), nullptr);
}

TEST(PublicKey, every_small_order_point_is_refused) {
  for (const canopen::SmallOrderPoint& p : canopen::kSmallOrder) {
    std::uint8_t key[32];
    EXPECT_EQ(load(p.encoding, key), PublicKeyStatus::small_order) << p.encoding;
    std::string upper = p.encoding;
    for (char& c : upper) c = static_cast<char>(std::toupper(c));
    EXPECT_EQ(load(upper, key), PublicKeyStatus::small_order) << upper;
  }
}

TEST(PublicKey, non_canonical_and_off_curve_keys_are_refused) {
  std::uint8_t key[32];
  for (const char* e : {canopen::kYp, canopen::kYp1, canopen::kYp3, canopen::kYmax, canopen::kIdentitySigned,
                        canopen::kMinusOneSigned})
    EXPECT_EQ(load(e, key), PublicKeyStatus::non_canonical) << e;
  EXPECT_EQ(load(canopen::kY2, key), PublicKeyStatus::not_on_curve);
}

TEST(PublicKey, rfc8032_keys_are_taken_as_digits_and_as_files) {
  for (const canopen::Rfc8032Vector& v : canopen::kRfc8032) {
    std::uint8_t key[32] = {};
    ASSERT_EQ(load(v.public_key, key), PublicKeyStatus::ok) << v.test;
    EXPECT_EQ(std::vector<std::uint8_t>(key, key + 32), hex(v.public_key));
    const std::string file = write_temp(std::string(v.public_key) + "\n");  // as `walkreach keygen` writes
    std::uint8_t from_file[32] = {};
    EXPECT_EQ(load(file, from_file), PublicKeyStatus::ok) << v.test;
    EXPECT_EQ(std::memcmp(key, from_file, 32), 0);
    std::remove(file.c_str());
  }
}

TEST(PublicKey, files_that_are_not_one_key_and_missing_files_are_refused) {
  std::uint8_t key[32];
  const std::string pk = canopen::kRfc8032[0].public_key;
  const std::string secret_file = write_temp(std::string(canopen::kRfc8032[0].secret) + pk + "\n");  // PREFIX.key
  EXPECT_EQ(load(secret_file, key), PublicKeyStatus::not_64_hex_digits);
  const std::string short_file = write_temp(pk.substr(0, 62) + "\n");
  EXPECT_EQ(load(short_file, key), PublicKeyStatus::not_64_hex_digits);
  const std::string junk_file = write_temp(pk.substr(0, 32) + "zz" + pk.substr(32) + "\n");
  EXPECT_EQ(load(junk_file, key), PublicKeyStatus::not_64_hex_digits);
  const std::string zero_file = write_temp(std::string(64, '0') + "\n");
  EXPECT_EQ(load(zero_file, key), PublicKeyStatus::small_order);
  for (const std::string& f : {secret_file, short_file, junk_file, zero_file}) std::remove(f.c_str());
  EXPECT_EQ(load("/nonexistent/walkreach.pub", key), PublicKeyStatus::unreadable);
  EXPECT_EQ(load(std::string(63, '1'), key), PublicKeyStatus::unreadable);  // not 64 digits, not a file
}

TEST(PublicKey, refusal_is_reported_with_the_reason) {
  std::uint8_t key[32];
  testing::internal::CaptureStderr();
  EXPECT_FALSE(load_public_key_or_report(std::string(64, '0').c_str(), key));
  const std::string err = testing::internal::GetCapturedStderr();
  EXPECT_NE(err.find("--public-key"), std::string::npos) << err;
  EXPECT_NE(err.find("refused: small_order"), std::string::npos) << err;
  testing::internal::CaptureStderr();
  EXPECT_TRUE(load_public_key_or_report(canopen::kRfc8032[1].public_key, key));
  EXPECT_EQ(testing::internal::GetCapturedStderr(), "");
}

}  // namespace
}  // namespace walkreach::app

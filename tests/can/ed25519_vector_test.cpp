// Ed25519 and SHA-512 against published vectors, for every build (the aarch64 build runs it
// under qemu, without libsodium): SHA-512 against the FIPS 180-4 examples (one block "abc",
// the two-block 896-bit message, one million 'a'); Ed25519 against RFC 8032 7.1 TEST 1, 2,
// 3 and TEST 1024, each refused with one bit of its message, signature or key flipped;
// three signatures made once with libsodium (crypto_sign_seed_keypair on
// SHA-256("walkreach test vector i"), crypto_sign_detached). Refusals by the encoding
// rules of RFC 8032 5.1.3 and 5.1.7: S >= L, y >= p, x = 0 with the sign bit set, points
// of small order, for the key A and for R. tests/can/ed25519_test.cpp checks the same
// against libsodium and builds forgeries under small-order keys.
#include <gtest/gtest.h>

#include <cstring>
#include <string>
#include <vector>

#include "firmware/canopen/ed25519.hpp"
#include "firmware/canopen/sha512.hpp"
#include "tests/can/ed25519_vectors.hpp"

namespace walkreach::canopen {
namespace {

std::vector<std::uint8_t> sha512(const std::uint8_t* data, std::size_t size, std::size_t piece) {
  Sha512 sha;
  for (std::size_t done = 0; done < size; done += piece) sha.update(data + done, std::min(piece, size - done));
  std::vector<std::uint8_t> d(64);
  sha.finish(d.data());
  return d;
}

std::vector<std::uint8_t> bytes(const std::string& s) { return std::vector<std::uint8_t>(s.begin(), s.end()); }

// FIPS 180-4 / its example document: SHA-512 of "abc" (one block), of the 896-bit message
// (the padding needs a second block) and of one million 'a', fed whole and in uneven pieces.
TEST(Sha512Vector, fips_180_4_one_block_two_block_and_million_a) {
  const auto abc = bytes("abc");
  const auto two = bytes(
      "abcdefghbcdefghicdefghijdefghijkefghijklfghijklmghijklmnhijklmnoijklmnopjklmnopqklmnopqrlmnopqrsmnopqrst"
      "nopqrstu");
  ASSERT_EQ(two.size() * 8, 896u);
  const std::vector<std::uint8_t> million(1000000, 'a');
  const auto abc_digest = hex(
      "ddaf35a193617abacc417349ae20413112e6fa4e89a97ea20a9eeee64b55d39a2192992a274fc1a836ba3c23a3feebbd454d4423643ce80e2a9ac94fa54ca49f");
  const auto two_digest = hex(
      "8e959b75dae313da8cf4f72814fc143f8f7779c6eb9f7fa17299aeadb6889018501d289e4900f7e4331b99dec4b5433ac7d329eeb6dd26545e96e55b874be909");
  const auto million_digest = hex(
      "e718483d0ce769644e2e42c7bc15b4638e1f98b13b2044285632a803afa973ebde0ff244877ea60a4cb0432ce577c31beb009c5c2c49aa2e4eadb217ad8cc09b");
  for (std::size_t piece : {std::size_t{1}, std::size_t{7}, std::size_t{128}, std::size_t{1000000}}) {
    EXPECT_EQ(sha512(abc.data(), abc.size(), piece), abc_digest) << "piece " << piece;
    EXPECT_EQ(sha512(two.data(), two.size(), piece), two_digest) << "piece " << piece;
    if (piece > 1) EXPECT_EQ(sha512(million.data(), million.size(), piece), million_digest) << "piece " << piece;
  }
}

// One flipped bit of the signature (every 7th and the top bits of R and S), of the key
// or of the message (first, middle, last): never valid.
void expect_refused_with_any_bit_flipped(std::vector<std::uint8_t> pk, std::vector<std::uint8_t> sig,
                                         std::vector<std::uint8_t> m, const char* what) {
  std::vector<int> sig_bits = {255, 256, 511};  // R's sign bit, S's lowest and top bits
  for (int bit = 0; bit < 512; bit += 7) sig_bits.push_back(bit);
  for (int bit : sig_bits) {
    sig[bit / 8] ^= static_cast<std::uint8_t>(1u << (bit % 8));
    EXPECT_NE(verify(pk, sig, m), VerifyStatus::valid) << what << ": signature bit " << bit;
    sig[bit / 8] ^= static_cast<std::uint8_t>(1u << (bit % 8));
  }
  for (int bit : {0, 1, 8, 31, 64, 127, 128, 200, 248, 254, 255}) {
    pk[bit / 8] ^= static_cast<std::uint8_t>(1u << (bit % 8));
    EXPECT_NE(verify(pk, sig, m), VerifyStatus::valid) << what << ": key bit " << bit;
    pk[bit / 8] ^= static_cast<std::uint8_t>(1u << (bit % 8));
  }
  const std::size_t message_bits = m.size() * 8;
  for (std::size_t bit : {std::size_t{0}, message_bits / 2, message_bits - 1}) {
    if (m.empty()) break;
    m[bit / 8] ^= static_cast<std::uint8_t>(1u << (bit % 8));
    EXPECT_NE(verify(pk, sig, m), VerifyStatus::valid) << what << ": message bit " << bit;
    m[bit / 8] ^= static_cast<std::uint8_t>(1u << (bit % 8));
  }
  m.push_back(0);  // one byte more (TEST 1's message is empty)
  EXPECT_EQ(verify(pk, sig, m), VerifyStatus::invalid) << what << ": message extended";
}

TEST(Ed25519Vector, rfc8032_tests_1_2_3_and_1024_verify_and_fail_with_a_bit_flipped) {
  for (const Rfc8032Vector& v : kRfc8032) {
    const auto pk = hex(v.public_key);
    const auto sig = hex(v.signature);
    const auto m = hex(v.message);
    EXPECT_EQ(check_public_key(pk.data()), PointStatus::ok) << v.test;
    EXPECT_EQ(verify(pk, sig, m), VerifyStatus::valid) << v.test;
    expect_refused_with_any_bit_flipped(pk, sig, m, v.test);
  }
  EXPECT_EQ(hex(kRfc8032[3].message).size(), 1023u);
}

TEST(Ed25519Vector, libsodium_vectors_verify_and_fail_when_tampered) {
  struct Vector {
    const char* pk;
    const char* sig;
    const char* message;
  };
  const Vector vectors[] = {
      {"09e05441f5a01bd9b827c78dfa20749dda1101d077d9b54e2c31746d3d0319b7",
       "53abbb3822fd9f8c130bc30bf6251f8ec408452dc8fd6d53f6e8528f3d0705f64b9eb72dbc0a878044b9c30fef3cfb91738e3129e5a71298ff8df71e37bcd20f",
       ""},
      {"d7751f32b0b26fb5e854cad0b105c4f866b3b7618c67d094f4f2641714e852a1",
       "24d4d3e747f11144a66296aee79e9ba485cce7c20180aee880b852e5ee08ecf532cb93f0b3e36570b190920476818be90ad7536f36600301f21328cb0a781d09",
       "walkreach"},
      {"ce7e1c13b73175f2b3e2e33ccbe34a8788da09777ee8e7af38a32ecb66d0b009",
       "a2fe87437de05623583bf4d5709855e59cef7536c0e308b20da88839e2d15c2fc5801815ee785a6b28b5cd39afa759a74708b72fb3e47ff1decce5fa4c649a08",
       nullptr},  // bytes 0..255 five times
  };
  for (const Vector& v : vectors) {
    std::vector<std::uint8_t> m;
    if (v.message != nullptr) {
      m = bytes(v.message);
    } else {
      for (int r = 0; r < 5; ++r)
        for (int i = 0; i < 256; ++i) m.push_back(static_cast<std::uint8_t>(i));
    }
    const auto pk = hex(v.pk);
    auto sig = hex(v.sig);
    EXPECT_EQ(verify(pk, sig, m), VerifyStatus::valid) << v.pk;
    sig[40] ^= 0x20;  // a bit of S: still < L, the group equation fails
    EXPECT_EQ(verify(pk, sig, m), VerifyStatus::invalid) << v.pk;
    sig[40] ^= 0x20;
    m.push_back(0);
    EXPECT_EQ(verify(pk, sig, m), VerifyStatus::invalid) << v.pk;
  }
}

// RFC 8032 5.1.7: S must be below L. S = L and S >= 2^253 (the top three bits of the
// 32 bytes, which libsodium's ED25519_COMPAT mode alone would look at) are refused.
TEST(Ed25519Vector, s_at_or_above_the_group_order_is_refused) {
  const auto pk = hex(kRfc8032[1].public_key);
  const auto m = hex(kRfc8032[1].message);
  const auto good = hex(kRfc8032[1].signature);
  const auto order = hex("edd3f55c1a631258d69cf7a2def9de1400000000000000000000000000000010");  // L
  std::vector<std::vector<std::uint8_t>> big_s = {order};
  auto l_plus_1 = order;
  l_plus_1[0] += 1;
  big_s.push_back(l_plus_1);
  std::vector<std::uint8_t> two_253(32, 0);
  two_253[31] = 0x20;
  big_s.push_back(two_253);
  big_s.push_back(std::vector<std::uint8_t>(32, 0xFF));  // 2^256 - 1
  // S + L: the group equation still holds ([L]B is the identity), only S is out of range.
  std::vector<std::uint8_t> s_plus_l(32);
  unsigned carry = 0;
  for (int i = 0; i < 32; ++i) {
    const unsigned v = good[32 + i] + order[i] + carry;
    s_plus_l[i] = static_cast<std::uint8_t>(v);
    carry = v >> 8;
  }
  big_s.push_back(s_plus_l);
  for (const auto& s : big_s) {
    auto sig = good;
    std::memcpy(sig.data() + 32, s.data(), 32);
    EXPECT_EQ(verify(pk, sig, m), VerifyStatus::s_out_of_range);
  }
  auto below = good;  // L - 1 is in range: refused by the equation, not by the range check
  std::memcpy(below.data() + 32, order.data(), 32);
  below[32] -= 1;
  EXPECT_EQ(verify(pk, below, m), VerifyStatus::invalid);
}

// Every one of the 8 small-order points, as key and as R.
TEST(Ed25519Vector, small_order_points_are_refused_as_key_and_as_r) {
  const auto pk = hex(kRfc8032[2].public_key);
  const auto m = hex(kRfc8032[2].message);
  const auto good = hex(kRfc8032[2].signature);
  for (const SmallOrderPoint& p : kSmallOrder) {
    const auto point = hex(p.encoding);
    EXPECT_EQ(check_public_key(point.data()), PointStatus::small_order) << p.encoding;
    EXPECT_EQ(verify(point, good, m), VerifyStatus::key_small_order) << p.encoding;
    auto sig = good;
    std::memcpy(sig.data(), point.data(), 32);
    EXPECT_EQ(verify(pk, sig, m), VerifyStatus::r_small_order) << p.encoding;
  }
}

// A = identity: R = B, S = 1 satisfies [S]B = R + [h]A for every message, whoever signs.
// The old verifier (decoding and the group equation only) accepted this; it is refused
// for the key's order, and the same with the key's two non-canonical spellings.
TEST(Ed25519Vector, forgery_under_the_identity_key_is_refused) {
  std::vector<std::uint8_t> forged = hex(kBasePoint);
  forged.resize(64, 0);
  forged[32] = 1;  // S = 1
  for (const char* message : {"", "a primitive table", "anything at all"}) {
    const auto m = bytes(message);
    EXPECT_EQ(verify(hex(kSmallOrder[0].encoding), forged, m), VerifyStatus::key_small_order);
    EXPECT_EQ(verify(hex(kYp1), forged, m), VerifyStatus::key_non_canonical);            // y = p + 1
    EXPECT_EQ(verify(hex(kIdentitySigned), forged, m), VerifyStatus::key_non_canonical);  // x = 0, sign 1
  }
}

// RFC 8032 5.1.3: y >= p, and x = 0 with the sign bit set, are decoding failures; for
// the key and for R. Off-curve y is refused as such.
TEST(Ed25519Vector, non_canonical_and_off_curve_encodings_are_refused_for_key_and_r) {
  const auto pk = hex(kRfc8032[1].public_key);
  const auto m = hex(kRfc8032[1].message);
  const auto good = hex(kRfc8032[1].signature);
  ASSERT_EQ(check_public_key(hex(kY3).data()), PointStatus::ok);  // y = 3: a point of large order
  const char* non_canonical[] = {kYp, kYp1, kYp3, kYmax, kIdentitySigned, kMinusOneSigned};
  for (const char* e : non_canonical) {
    const auto point = hex(e);
    EXPECT_EQ(check_public_key(point.data()), PointStatus::non_canonical) << e;
    EXPECT_EQ(verify(point, good, m), VerifyStatus::key_non_canonical) << e;
    auto sig = good;
    std::memcpy(sig.data(), point.data(), 32);
    EXPECT_EQ(verify(pk, sig, m), VerifyStatus::r_non_canonical) << e;
  }
  const auto off = hex(kY2);
  EXPECT_EQ(check_public_key(off.data()), PointStatus::not_on_curve);
  EXPECT_EQ(verify(off, good, m), VerifyStatus::key_not_on_curve);
  auto sig = good;
  std::memcpy(sig.data(), off.data(), 32);
  EXPECT_EQ(verify(pk, sig, m), VerifyStatus::r_not_on_curve);
  // y = 3 as R: a valid point, not this signature's R.
  std::memcpy(sig.data(), hex(kY3).data(), 32);
  EXPECT_EQ(verify(pk, sig, m), VerifyStatus::invalid);
}

TEST(Ed25519Vector, status_names_are_stable) {
  EXPECT_STREQ(name(VerifyStatus::key_small_order), "key_small_order");
  EXPECT_STREQ(name(VerifyStatus::r_non_canonical), "r_non_canonical");
  EXPECT_STREQ(name(VerifyStatus::s_out_of_range), "s_out_of_range");
  EXPECT_STREQ(name(PointStatus::small_order), "small_order");
  EXPECT_STREQ(name(PointStatus::non_canonical), "non_canonical");
  EXPECT_STREQ(name(PointStatus::not_on_curve), "not_on_curve");
}

}  // namespace
}  // namespace walkreach::canopen

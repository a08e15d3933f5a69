// The firmware's Ed25519 verifier against libsodium (the library the host signs with):
// libsodium's signatures on random messages verify, and every tampering libsodium rejects
// (flipped message, signature or key bit; S + L) is rejected too. Plus SHA-512 against
// libsodium's crypto_hash_sha512 across block-boundary lengths, and RFC 8032 test vector 1.
#include <gtest/gtest.h>
#include <sodium.h>

#include <cstring>
#include <random>
#include <vector>

#include "firmware/canopen/ed25519.hpp"
#include "firmware/canopen/sha512.hpp"

namespace walkreach::canopen {
namespace {

std::vector<std::uint8_t> hex(const char* s) {
  std::vector<std::uint8_t> out;
  for (std::size_t i = 0; s[i] && s[i + 1]; i += 2) {
    unsigned v = 0;
    std::sscanf(s + i, "%2x", &v);
    out.push_back(static_cast<std::uint8_t>(v));
  }
  return out;
}

VerifyStatus verify(const std::uint8_t* pk, const std::uint8_t* sig, const std::vector<std::uint8_t>& m) {
  Ed25519Verifier v;
  v.begin(pk, sig, m.data(), m.size());
  return v.run();
}

TEST(Sha512, matches_libsodium_at_every_length_around_block_boundaries) {
  ASSERT_GE(sodium_init(), 0);
  std::mt19937 rng(1);
  std::vector<std::uint8_t> data(1000);
  for (auto& b : data) b = static_cast<std::uint8_t>(rng());
  for (std::size_t n : {0, 1, 3, 55, 111, 112, 113, 127, 128, 129, 239, 240, 255, 256, 257, 999}) {
    std::uint8_t ours[64], theirs[64];
    Sha512 sha;
    // fed in uneven pieces
    std::size_t done = 0, piece = 1;
    while (done < n) {
      const std::size_t k = std::min(piece, n - done);
      sha.update(data.data() + done, k);
      done += k;
      piece = piece * 3 + 1;
    }
    sha.finish(ours);
    crypto_hash_sha512(theirs, data.data(), n);
    EXPECT_EQ(std::memcmp(ours, theirs, 64), 0) << "length " << n;
  }
}

TEST(Ed25519, rfc8032_test_vector_1_verifies) {
  const auto pk = hex("d75a980182b10ab7d54bfed3c964073a0ee172f3daa62325af021a68f707511a");
  const auto sig = hex(
      "e5564300c360ac729086e2cc806e828a84877f1eb8e5d974d873e065224901555fb8821590a33bacc61e39701cf9b46bd25bf5f0595bbe24655141438e7a100b");
  EXPECT_EQ(verify(pk.data(), sig.data(), {}), VerifyStatus::valid);
  EXPECT_EQ(crypto_sign_verify_detached(sig.data(), nullptr, 0, pk.data()), 0);  // same truth
}

TEST(Ed25519, libsodium_signatures_verify_and_tampering_is_rejected_like_libsodium) {
  ASSERT_GE(sodium_init(), 0);
  std::mt19937 rng(7);
  for (int trial = 0; trial < 12; ++trial) {
    std::uint8_t pk[32], sk[64], sig[64];
    crypto_sign_keypair(pk, sk);
    std::vector<std::uint8_t> m(static_cast<std::size_t>(rng() % 40000));  // crosses 16 KiB hashing steps
    for (auto& b : m) b = static_cast<std::uint8_t>(rng());
    crypto_sign_detached(sig, nullptr, m.data(), m.size(), sk);
    ASSERT_EQ(verify(pk, sig, m), VerifyStatus::valid) << "trial " << trial;

    std::uint8_t bad[64];
    std::memcpy(bad, sig, 64);
    bad[rng() % 64] ^= static_cast<std::uint8_t>(1u << (rng() % 8));
    EXPECT_NE(crypto_sign_verify_detached(bad, m.data(), m.size(), pk), 0);
    EXPECT_EQ(verify(pk, bad, m), VerifyStatus::invalid);
    if (!m.empty()) {
      auto m2 = m;
      m2[rng() % m2.size()] ^= 0x01;
      EXPECT_EQ(verify(pk, sig, m2), VerifyStatus::invalid);
    }
    std::uint8_t other_pk[32], other_sk[64];
    crypto_sign_keypair(other_pk, other_sk);
    EXPECT_EQ(verify(other_pk, sig, m), VerifyStatus::invalid);
  }
}

TEST(Ed25519, s_plus_order_is_refused_as_malleable) {
  ASSERT_GE(sodium_init(), 0);
  std::uint8_t pk[32], sk[64], sig[64];
  crypto_sign_keypair(pk, sk);
  const std::vector<std::uint8_t> m = {1, 2, 3};
  crypto_sign_detached(sig, nullptr, m.data(), m.size(), sk);
  // S + L (little-endian add): same group equation, but not canonical.
  const std::uint8_t order[32] = {0xED, 0xD3, 0xF5, 0x5C, 0x1A, 0x63, 0x12, 0x58, 0xD6, 0x9C, 0xF7,
                                  0xA2, 0xDE, 0xF9, 0xDE, 0x14, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0x10};
  unsigned carry = 0;
  for (int i = 0; i < 32; ++i) {
    const unsigned v = sig[32 + i] + order[i] + carry;
    sig[32 + i] = static_cast<std::uint8_t>(v);
    carry = v >> 8;
  }
  EXPECT_NE(crypto_sign_verify_detached(sig, m.data(), m.size(), pk), 0);
  EXPECT_EQ(verify(pk, sig, m), VerifyStatus::invalid);
}

TEST(Ed25519, each_step_is_bounded_and_the_verifier_is_incremental) {
  std::uint8_t pk[32], sk[64], sig[64];
  crypto_sign_keypair(pk, sk);
  std::vector<std::uint8_t> m(256 * 1024, 0x5A);
  crypto_sign_detached(sig, nullptr, m.data(), m.size(), sk);
  Ed25519Verifier v;
  v.begin(pk, sig, m.data(), m.size());
  int steps = 0;
  while (v.step() == VerifyStatus::pending) ++steps;
  EXPECT_EQ(v.status(), VerifyStatus::valid);
  // 3 set-up steps, 16 hashing steps of 16 KiB, 8 multiplication steps, 1 comparison.
  EXPECT_EQ(steps, 3 + 16 + 8);
}

}  // namespace
}  // namespace walkreach::canopen

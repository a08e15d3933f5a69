// Ed25519 and SHA-512 against fixed vectors, for builds without libsodium (aarch64 under
// qemu): RFC 8032 7.1 test 1, three signatures made once with libsodium
// (crypto_sign_seed_keypair on SHA-256("walkreach test vector i"), crypto_sign_detached),
// and the FIPS 180-2 "abc" digest. Each vector is also checked to fail when tampered.
#include <gtest/gtest.h>

#include <cstring>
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

VerifyStatus verify(const std::vector<std::uint8_t>& pk, const std::vector<std::uint8_t>& sig,
                    const std::vector<std::uint8_t>& m) {
  Ed25519Verifier v;
  v.begin(pk.data(), sig.data(), m.data(), m.size());
  return v.run();
}

TEST(Sha512Vector, fips_abc) {
  Sha512 sha;
  const std::uint8_t abc[3] = {'a', 'b', 'c'};
  sha.update(abc, 3);
  std::uint8_t d[64];
  sha.finish(d);
  EXPECT_EQ(std::vector<std::uint8_t>(d, d + 64),
            hex("ddaf35a193617abacc417349ae20413112e6fa4e89a97ea20a9eeee64b55d39a"
                "2192992a274fc1a836ba3c23a3feebbd454d4423643ce80e2a9ac94fa54ca49f"));
}

struct Vector {
  const char* pk;
  const char* sig;
  int message;  // 0: empty, 1: "walkreach", 2: bytes 0..255 five times
};

std::vector<std::uint8_t> message(int kind) {
  if (kind == 0) return {};
  if (kind == 1) return {'w', 'a', 'l', 'k', 'r', 'e', 'a', 'c', 'h'};
  std::vector<std::uint8_t> m;
  for (int r = 0; r < 5; ++r)
    for (int i = 0; i < 256; ++i) m.push_back(static_cast<std::uint8_t>(i));
  return m;
}

TEST(Ed25519Vector, rfc8032_and_libsodium_vectors_verify_and_fail_when_tampered) {
  const Vector vectors[] = {
      {"d75a980182b10ab7d54bfed3c964073a0ee172f3daa62325af021a68f707511a",
       "e5564300c360ac729086e2cc806e828a84877f1eb8e5d974d873e065224901555fb8821590a33bacc61e39701cf9b46bd25bf5f0595bbe24655141438e7a100b",
       0},
      {"09e05441f5a01bd9b827c78dfa20749dda1101d077d9b54e2c31746d3d0319b7",
       "53abbb3822fd9f8c130bc30bf6251f8ec408452dc8fd6d53f6e8528f3d0705f64b9eb72dbc0a878044b9c30fef3cfb91738e3129e5a71298ff8df71e37bcd20f",
       0},
      {"d7751f32b0b26fb5e854cad0b105c4f866b3b7618c67d094f4f2641714e852a1",
       "24d4d3e747f11144a66296aee79e9ba485cce7c20180aee880b852e5ee08ecf532cb93f0b3e36570b190920476818be90ad7536f36600301f21328cb0a781d09",
       1},
      {"ce7e1c13b73175f2b3e2e33ccbe34a8788da09777ee8e7af38a32ecb66d0b009",
       "a2fe87437de05623583bf4d5709855e59cef7536c0e308b20da88839e2d15c2fc5801815ee785a6b28b5cd39afa759a74708b72fb3e47ff1decce5fa4c649a08",
       2},
  };
  for (const Vector& v : vectors) {
    const auto pk = hex(v.pk);
    auto sig = hex(v.sig);
    auto m = message(v.message);
    EXPECT_EQ(verify(pk, sig, m), VerifyStatus::valid) << v.pk;
    sig[10] ^= 0x20;
    EXPECT_EQ(verify(pk, sig, m), VerifyStatus::invalid) << v.pk;
    sig[10] ^= 0x20;
    m.push_back(0);
    EXPECT_EQ(verify(pk, sig, m), VerifyStatus::invalid) << v.pk;
  }
}

}  // namespace
}  // namespace walkreach::canopen

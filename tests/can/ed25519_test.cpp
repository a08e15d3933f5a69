// The firmware's Ed25519 verifier against libsodium (the library the host signs with, and
// whose crypto_sign_verify_detached rules the firmware follows: S < L, R and A not of small
// order, A canonical). Checked here:
//  - the test data (tests/can/ed25519_vectors.hpp) is what it claims: RFC 8032 seeds give
//    the keys and signatures, the 8 small-order encodings are distinct points of orders
//    1, 2, 4, 4, 8, 8, 8, 8 (point arithmetic by libsodium's crypto_core_ed25519_add);
//  - forgeries without any secret under each small-order key (R = [S]B, messages searched
//    until h = 0 mod the key's order) satisfy the group equation [S]B = R + [h]A, which
//    is all the old verifier checked, and are refused now, as libsodium refuses them;
//  - a small-order R (the identity, S = h a by the key's owner) satisfies the equation and
//    is refused; non-canonical R and A are refused;
//  - verdicts agree with libsodium on every case built here, on libsodium's signatures on
//    random messages and on their tampered copies; SHA-512 agrees with crypto_hash_sha512.
#include <gtest/gtest.h>
#include <sodium.h>

#include <algorithm>
#include <cstring>
#include <random>
#include <string>
#include <vector>

#include "firmware/canopen/ed25519.hpp"
#include "firmware/canopen/sha512.hpp"
#include "tests/can/ed25519_vectors.hpp"

namespace walkreach::canopen {
namespace {

using Bytes = std::vector<std::uint8_t>;

struct Sodium : ::testing::Test {
  void SetUp() override { ASSERT_GE(sodium_init(), 0); }
};

const Bytes kIdentity = hex("0100000000000000000000000000000000000000000000000000000000000000");

// libsodium's verdict and ours must agree; returns ours.
VerifyStatus verify_both(const Bytes& pk, const Bytes& sig, const Bytes& m, const std::string& what) {
  const VerifyStatus ours = verify(pk, sig, m);
  const bool sodium_valid = crypto_sign_verify_detached(sig.data(), m.data(), m.size(), pk.data()) == 0;
  EXPECT_EQ(ours == VerifyStatus::valid, sodium_valid) << what << ": ours " << name(ours);
  return ours;
}

// ---- libsodium point and scalar arithmetic (independent of the firmware's) -------------
Bytes add(const Bytes& p, const Bytes& q) {
  Bytes r(32);
  EXPECT_EQ(crypto_core_ed25519_add(r.data(), p.data(), q.data()), 0);
  return r;
}

// [k]P, k a 32-byte little-endian scalar, by double-and-add with crypto_core_ed25519_add
// (which, unlike crypto_scalarmult_ed25519, takes points of small order).
Bytes multiply(const Bytes& k, const Bytes& p) {
  Bytes acc = kIdentity;
  for (int bit = 255; bit >= 0; --bit) {
    acc = add(acc, acc);
    if ((k[bit / 8] >> (bit % 8)) & 1) acc = add(acc, p);
  }
  return acc;
}

Bytes small_scalar(unsigned v) {
  Bytes k(32, 0);
  k[0] = static_cast<std::uint8_t>(v);
  return k;
}

Bytes base_times(const Bytes& s) {  // [s]B, s != 0 mod L
  Bytes r(32);
  EXPECT_EQ(crypto_scalarmult_ed25519_base_noclamp(r.data(), s.data()), 0);
  return r;
}

// h = SHA-512(R || A || M) mod L, as RFC 8032 5.1.7 step 2.
Bytes challenge(const Bytes& r, const Bytes& a, const Bytes& m) {
  crypto_hash_sha512_state st;
  crypto_hash_sha512_init(&st);
  crypto_hash_sha512_update(&st, r.data(), 32);
  crypto_hash_sha512_update(&st, a.data(), 32);
  crypto_hash_sha512_update(&st, m.data(), m.size());
  std::uint8_t digest[64];
  crypto_hash_sha512_final(&st, digest);
  Bytes h(32);
  crypto_core_ed25519_scalar_reduce(h.data(), digest);
  return h;
}

// A scalar mod L derived from a label (deterministic runs).
Bytes scalar(const std::string& label) {
  std::uint8_t digest[64];
  crypto_hash_sha512(digest, reinterpret_cast<const std::uint8_t*>(label.data()), label.size());
  Bytes k(32);
  crypto_core_ed25519_scalar_reduce(k.data(), digest);
  return k;
}

Bytes message(const std::string& prefix, int i) {
  const std::string s = prefix + " #" + std::to_string(i);
  return Bytes(s.begin(), s.end());
}

Bytes signature(const Bytes& r, const Bytes& s) {
  Bytes sig = r;
  sig.insert(sig.end(), s.begin(), s.end());
  return sig;
}

// A key pair with its secret scalar a (mod L): the signer's side, for signatures libsodium
// would not make (chosen R).
struct Signer {
  Bytes pk = Bytes(32), sk = Bytes(64), a = Bytes(32);
  explicit Signer(const Bytes& seed) {
    crypto_sign_seed_keypair(pk.data(), sk.data(), seed.data());
    std::uint8_t clamped[32], wide[64] = {};
    crypto_sign_ed25519_sk_to_curve25519(clamped, sk.data());  // the clamped SHA-512(seed)[0, 32)
    std::memcpy(wide, clamped, 32);
    crypto_core_ed25519_scalar_reduce(a.data(), wide);
  }
};

// ---- the test data ----------------------------------------------------------------------
TEST_F(Sodium, rfc8032_vectors_are_what_libsodium_makes_from_their_seeds_and_verify) {
  for (const Rfc8032Vector& v : kRfc8032) {
    const Signer signer(hex(v.secret));
    EXPECT_EQ(signer.pk, hex(v.public_key)) << v.test;
    EXPECT_EQ(base_times(signer.a), signer.pk) << v.test;  // A = [a]B
    const Bytes m = hex(v.message);
    Bytes sig(64);
    crypto_sign_detached(sig.data(), nullptr, m.data(), m.size(), signer.sk.data());
    EXPECT_EQ(sig, hex(v.signature)) << v.test;
    EXPECT_EQ(verify_both(signer.pk, sig, m, v.test), VerifyStatus::valid);
    // One bit of R, of S, of the key, of the message (or one byte more): both refuse.
    for (int bit : {0, 77, 254, 255, 256, 300, 503}) {
      Bytes bad = sig;
      bad[bit / 8] ^= static_cast<std::uint8_t>(1u << (bit % 8));
      EXPECT_NE(verify_both(signer.pk, bad, m, std::string(v.test) + " sig bit " + std::to_string(bit)),
                VerifyStatus::valid);
    }
    for (int bit : {0, 100, 254, 255}) {
      Bytes bad = signer.pk;
      bad[bit / 8] ^= static_cast<std::uint8_t>(1u << (bit % 8));
      EXPECT_NE(verify_both(bad, sig, m, std::string(v.test) + " key bit " + std::to_string(bit)), VerifyStatus::valid);
    }
    Bytes longer = m;
    longer.push_back(0);
    EXPECT_EQ(verify_both(signer.pk, sig, longer, v.test), VerifyStatus::invalid);
  }
}

TEST_F(Sodium, the_eight_small_order_encodings_are_the_torsion_points) {
  std::vector<Bytes> seen;
  for (const SmallOrderPoint& p : kSmallOrder) {
    const Bytes point = hex(p.encoding);
    EXPECT_EQ(multiply(small_scalar(static_cast<unsigned>(p.order)), point), kIdentity) << p.encoding;
    if (p.order > 1)
      EXPECT_NE(multiply(small_scalar(static_cast<unsigned>(p.order / 2)), point), kIdentity) << p.encoding;
    EXPECT_EQ(std::find(seen.begin(), seen.end(), point), seen.end());
    seen.push_back(point);
  }
  // y = 3 is a curve point (its double exists), y = 2 is not (libsodium refuses to add it).
  Bytes r(32);
  EXPECT_EQ(crypto_core_ed25519_add(r.data(), hex(kY3).data(), hex(kY3).data()), 0);
  EXPECT_NE(crypto_core_ed25519_add(r.data(), hex(kY2).data(), hex(kY2).data()), 0);
}

// ---- forgeries ----------------------------------------------------------------------
// Under a key A of small order n no secret is needed: take any S, R = [S]B, and try
// messages until n divides h; then [h]A is the identity and [S]B = R + [h]A. The old
// verifier, which checked decoding and this equation only, returned valid for each.
TEST_F(Sodium, forgery_under_each_small_order_key_is_refused_though_the_group_equation_holds) {
  for (const SmallOrderPoint& p : kSmallOrder) {
    const Bytes a = hex(p.encoding);
    const Bytes s = scalar(std::string("any S for ") + p.encoding);
    const Bytes r = base_times(s);
    Bytes m, h;
    int tries = 0;
    do {
      m = message("forged primitive table", tries++);
      h = challenge(r, a, m);
    } while ((h[0] & (p.order - 1)) != 0 && tries < 1000);  // n | 8 and h < L: h mod n = h[0] mod n
    ASSERT_LT(tries, 1000);
    const Bytes sig = signature(r, s);
    // The group equation holds (libsodium's arithmetic): [S]B = R + [h]A.
    EXPECT_EQ(multiply(h, a), kIdentity) << p.encoding;
    EXPECT_EQ(add(r, multiply(h, a)), base_times(s)) << p.encoding;
    // Refused, by both.
    EXPECT_NE(crypto_sign_verify_detached(sig.data(), m.data(), m.size(), a.data()), 0) << p.encoding;
    EXPECT_EQ(verify_both(a, sig, m, p.encoding), VerifyStatus::key_small_order) << p.encoding;
    EXPECT_EQ(check_public_key(a.data()), PointStatus::small_order) << p.encoding;
  }
}

// R = identity and S = h a (made by the key's owner): [S]B = [h]A = R + [h]A holds; the old
// verifier accepted it. libsodium refuses a small-order R, and so does the firmware. The
// same signature with R spelled non-canonically (y = p + 1, or x = 0 with the sign bit
// set) is refused as non-canonical.
TEST_F(Sodium, small_order_or_non_canonical_r_is_refused_though_the_group_equation_holds) {
  const Signer signer(hex(kRfc8032[0].secret));
  const char* spellings[] = {"0100000000000000000000000000000000000000000000000000000000000000", kYp1,
                             kIdentitySigned};
  const VerifyStatus expected[] = {VerifyStatus::r_small_order, VerifyStatus::r_non_canonical,
                                   VerifyStatus::r_non_canonical};
  for (int k = 0; k < 3; ++k) {
    const Bytes r = hex(spellings[k]);
    const Bytes m = message("table with R = identity", k);
    const Bytes h = challenge(r, signer.pk, m);
    Bytes s(32);
    crypto_core_ed25519_scalar_mul(s.data(), h.data(), signer.a.data());
    EXPECT_EQ(base_times(s), add(kIdentity, multiply(h, signer.pk))) << spellings[k];  // R decodes to the identity
    EXPECT_EQ(verify_both(signer.pk, signature(r, s), m, spellings[k]), expected[k]);
  }
  // Every small-order R with an honest key is refused (the equation cannot hold for them).
  const Bytes m = hex(kRfc8032[0].message);
  const Bytes good = hex(kRfc8032[0].signature);
  for (const SmallOrderPoint& p : kSmallOrder) {
    Bytes sig = good;
    std::memcpy(sig.data(), hex(p.encoding).data(), 32);
    EXPECT_EQ(verify_both(signer.pk, sig, m, p.encoding), VerifyStatus::r_small_order);
  }
}

// A = identity spelled y = p + 1 or with the sign bit set: R = B, S = 1 would satisfy the
// equation for any message. Refused as non-canonical; libsodium refuses too.
TEST_F(Sodium, non_canonical_keys_are_refused) {
  Bytes forged = hex(kBasePoint);
  forged.resize(64, 0);
  forged[32] = 1;
  EXPECT_EQ(base_times(small_scalar(1)), hex(kBasePoint));  // R = [1]B
  const Bytes m = message("forged", 0);
  for (const char* e : {kYp1, kIdentitySigned, kMinusOneSigned}) {
    EXPECT_EQ(verify_both(hex(e), forged, m, e), VerifyStatus::key_non_canonical);
  }
  // y = p + 3: a second spelling of the large-order point y = 3.
  const Bytes good = hex(kRfc8032[1].signature);
  const Bytes m2 = hex(kRfc8032[1].message);
  EXPECT_EQ(verify_both(hex(kYp3), good, m2, "y = p + 3"), VerifyStatus::key_non_canonical);
  EXPECT_EQ(verify_both(hex(kYp), good, m2, "y = p"), VerifyStatus::key_non_canonical);
  EXPECT_EQ(verify_both(hex(kY2), good, m2, "y = 2"), VerifyStatus::key_not_on_curve);
  Bytes sig = good;
  std::memcpy(sig.data(), hex(kYp3).data(), 32);
  EXPECT_EQ(verify_both(hex(kRfc8032[1].public_key), sig, m2, "R: y = p + 3"), VerifyStatus::r_non_canonical);
  std::memcpy(sig.data(), hex(kY2).data(), 32);
  EXPECT_EQ(verify_both(hex(kRfc8032[1].public_key), sig, m2, "R: y = 2"), VerifyStatus::r_not_on_curve);
}

// A key of mixed order (A + T, T of order 8) is not of small order: libsodium 1.0.18 takes
// it (no subgroup check), and its owner's signatures verify where 8 divides h. Same verdict.
TEST_F(Sodium, mixed_order_key_gets_libsodiums_verdict) {
  const Signer signer(hex(kRfc8032[2].secret));
  const Bytes mixed = add(signer.pk, hex(kSmallOrder[4].encoding));
  EXPECT_EQ(check_public_key(mixed.data()), PointStatus::ok);
  int accepted = 0, refused = 0;
  for (int i = 0; i < 400 && (accepted < 2 || refused < 2); ++i) {
    const Bytes r_scalar = scalar("mixed r " + std::to_string(i));
    const Bytes r = base_times(r_scalar);
    const Bytes m = message("mixed", i);
    const Bytes h = challenge(r, mixed, m);
    Bytes ha(32), s(32);
    crypto_core_ed25519_scalar_mul(ha.data(), h.data(), signer.a.data());
    crypto_core_ed25519_scalar_add(s.data(), r_scalar.data(), ha.data());
    const VerifyStatus v = verify_both(mixed, signature(r, s), m, "mixed " + std::to_string(i));
    EXPECT_EQ(v == VerifyStatus::valid, (h[0] & 7) == 0) << i;
    (v == VerifyStatus::valid ? accepted : refused)++;
  }
  EXPECT_GE(accepted, 2);  // both verdicts were compared
  EXPECT_GE(refused, 2);
}

// ---- S range ------------------------------------------------------------------------
TEST_F(Sodium, s_at_or_above_the_order_is_refused_like_libsodium) {
  Bytes pk(32), sk(64), sig(64);
  crypto_sign_keypair(pk.data(), sk.data());
  const Bytes m = {1, 2, 3};
  crypto_sign_detached(sig.data(), nullptr, m.data(), m.size(), sk.data());
  const Bytes order = hex("edd3f55c1a631258d69cf7a2def9de1400000000000000000000000000000010");
  // S + L (little-endian add): the same group equation, but not canonical.
  Bytes plus = sig;
  unsigned carry = 0;
  for (int i = 0; i < 32; ++i) {
    const unsigned v = sig[32 + i] + order[i] + carry;
    plus[32 + i] = static_cast<std::uint8_t>(v);
    carry = v >> 8;
  }
  EXPECT_EQ(verify_both(pk, plus, m, "S + L"), VerifyStatus::s_out_of_range);
  Bytes at = sig;
  std::memcpy(at.data() + 32, order.data(), 32);
  EXPECT_EQ(verify_both(pk, at, m, "S = L"), VerifyStatus::s_out_of_range);
  for (std::uint8_t top : {0x20, 0x40, 0x80, 0xE0}) {  // S >= 2^253
    Bytes big = sig;
    big[63] = static_cast<std::uint8_t>(big[63] | top);
    EXPECT_EQ(verify_both(pk, big, m, "S >= 2^253"), VerifyStatus::s_out_of_range);
  }
}

// ---- random signatures ----------------------------------------------------------------
TEST_F(Sodium, sha512_matches_libsodium_at_every_length_around_block_boundaries) {
  std::mt19937 rng(1);
  Bytes data(1000);
  for (auto& b : data) b = static_cast<std::uint8_t>(rng());
  for (std::size_t n : {0, 1, 3, 55, 111, 112, 113, 127, 128, 129, 239, 240, 255, 256, 257, 999}) {
    std::uint8_t ours[64], theirs[64];
    Sha512 sha;
    std::size_t done = 0, piece = 1;  // fed in uneven pieces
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

TEST_F(Sodium, libsodium_signatures_verify_and_tampering_gets_libsodiums_verdict) {
  std::mt19937 rng(7);
  for (int trial = 0; trial < 12; ++trial) {
    Bytes pk(32), sk(64), sig(64);
    crypto_sign_keypair(pk.data(), sk.data());
    Bytes m(static_cast<std::size_t>(rng() % 40000));  // crosses 16 KiB hashing steps
    for (auto& b : m) b = static_cast<std::uint8_t>(rng());
    crypto_sign_detached(sig.data(), nullptr, m.data(), m.size(), sk.data());
    ASSERT_EQ(verify_both(pk, sig, m, "trial"), VerifyStatus::valid) << "trial " << trial;
    for (int k = 0; k < 8; ++k) {
      Bytes bad = sig;
      bad[rng() % 64] ^= static_cast<std::uint8_t>(1u << (rng() % 8));
      EXPECT_NE(verify_both(pk, bad, m, "flipped signature bit"), VerifyStatus::valid);
      Bytes bad_key = pk;
      bad_key[rng() % 32] ^= static_cast<std::uint8_t>(1u << (rng() % 8));
      EXPECT_NE(verify_both(bad_key, sig, m, "flipped key bit"), VerifyStatus::valid);
    }
    if (!m.empty()) {
      Bytes m2 = m;
      m2[rng() % m2.size()] ^= 0x01;
      EXPECT_EQ(verify_both(pk, sig, m2, "flipped message bit"), VerifyStatus::invalid);
    }
    Bytes other_pk(32), other_sk(64);
    crypto_sign_keypair(other_pk.data(), other_sk.data());
    EXPECT_EQ(verify_both(other_pk, sig, m, "another key"), VerifyStatus::invalid);
  }
}

// Random 32-byte strings as keys and as R: whatever each is (off the curve about half the
// time), both verdicts agree (all refusals).
TEST_F(Sodium, random_encodings_as_key_or_r_get_libsodiums_verdict) {
  const Bytes pk = hex(kRfc8032[3].public_key);
  const Bytes good = hex(kRfc8032[3].signature);
  const Bytes m = hex(kRfc8032[3].message);
  int statuses[10] = {};
  for (int i = 0; i < 60; ++i) {
    Bytes random(32);
    randombytes_buf(random.data(), 32);
    ++statuses[static_cast<int>(verify_both(random, good, m, "random key"))];
    Bytes sig = good;
    std::memcpy(sig.data(), random.data(), 32);
    ++statuses[static_cast<int>(verify_both(pk, sig, m, "random R"))];
  }
  EXPECT_EQ(statuses[static_cast<int>(VerifyStatus::valid)], 0);
}

TEST_F(Sodium, each_step_is_bounded_and_the_verifier_is_incremental) {
  Bytes pk(32), sk(64), sig(64);
  crypto_sign_keypair(pk.data(), sk.data());
  Bytes m(256 * 1024, 0x5A);
  crypto_sign_detached(sig.data(), nullptr, m.data(), m.size(), sk.data());
  Ed25519Verifier v;
  v.begin(pk.data(), sig.data(), m.data(), m.size());
  int steps = 0;
  while (v.step() == VerifyStatus::pending) ++steps;
  EXPECT_EQ(v.status(), VerifyStatus::valid);
  // 3 set-up steps (constants and S, base point, A and R), 16 hashing steps of 16 KiB,
  // 8 multiplication steps, 1 comparison.
  EXPECT_EQ(steps, 3 + 16 + 8);
}

}  // namespace
}  // namespace walkreach::canopen

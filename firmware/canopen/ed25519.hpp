// Ed25519 signature verification (RFC 8032 5.1.7), written for the firmware: fixed
// storage, no heap, and incremental — step() does a bounded amount of work, so checking a
// 256 KiB table never stretches a 5 ms tick (docs/can.md "Signature"). Tested against
// libsodium (tests/can/ed25519_test.cpp), which the host uses to sign, and against the
// RFC 8032 7.1 vectors (tests/can/ed25519_vector_test.cpp).
//
// Refused before the group equation is evaluated (the same verdicts as libsodium's
// crypto_sign_verify_detached): S >= L; a public key A or a commitment R whose encoding is
// not canonical (y >= p, or x = 0 with the sign bit set), that is not on the curve, or
// that is a point of small order ([8]P = identity, the 8 points of the torsion subgroup).
// A small-order key would let anyone forge: with R = [S]B, every message whose h kills A
// verifies. Then [S]B = R + [SHA-512(R || A || M)]A is checked by comparing the encoding of
// [S]B - [h]A with R (cofactorless, as libsodium).
#pragma once

#include <cstddef>
#include <cstdint>

#include "firmware/canopen/sha512.hpp"

namespace walkreach::canopen {

inline constexpr std::size_t kEd25519PublicKeyBytes = 32;
inline constexpr std::size_t kEd25519SignatureBytes = 64;

// Why a point encoding (a public key, or R of a signature) is refused. Names are stable.
enum class [[nodiscard]] PointStatus : std::uint8_t {
  ok = 0,
  non_canonical = 1,  // y >= p, or x = 0 with the sign bit set (RFC 8032 5.1.3)
  not_on_curve = 2,   // no x with -x^2 + y^2 = 1 + d x^2 y^2
  small_order = 3,    // one of the 8 points of order 1, 2, 4 or 8
};
const char* name(PointStatus s);
const char* describe(PointStatus s);  // one human sentence

// Checks a public key as the controller loads it (--public-key): ok only for a canonical
// encoding of a curve point that is not of small order. Blocking (two field
// exponentiations); for start-up, not for the tick.
PointStatus check_public_key(const std::uint8_t key[32]);

// Verdict of a verification. Names are stable (logs, tests).
enum class [[nodiscard]] VerifyStatus : std::uint8_t {
  pending = 0,
  valid = 1,
  invalid = 2,            // well-formed, but [S]B != R + [h]A: another key, message or signature
  s_out_of_range = 3,     // S >= L (malleable)
  key_non_canonical = 4,  // the public key A: see PointStatus
  key_not_on_curve = 5,
  key_small_order = 6,
  r_non_canonical = 7,    // R, the first half of the signature
  r_not_on_curve = 8,
  r_small_order = 9,
};
const char* name(VerifyStatus s);

class Ed25519Verifier {
 public:
  using Fe = std::int64_t[16];  // GF(2^255 - 19), 16 limbs of 16 bits
  struct Point {
    std::int64_t x[16], y[16], z[16], t[16];
  };

  // Copies key and signature; the message must stay unchanged until step() is done.
  void begin(const std::uint8_t public_key[32], const std::uint8_t signature[64], const std::uint8_t* message,
             std::size_t size);
  // One bounded piece of work (one field inversion, the decoding and order checks of A
  // and R, 16 KiB of hashing or 32 bits of the double scalar multiplication).
  VerifyStatus step();
  // Runs to the end (tests, start-up).
  VerifyStatus run();
  VerifyStatus status() const { return status_; }

 private:
  enum class Phase : std::uint8_t { constants, base_point, decode_key, hash, multiply, compare, done };
  Phase phase_ = Phase::done;
  VerifyStatus status_ = VerifyStatus::invalid;
  std::uint8_t key_[32] = {};
  std::uint8_t signature_[64] = {};
  const std::uint8_t* message_ = nullptr;
  std::size_t size_ = 0;
  std::size_t hashed_ = 0;
  Sha512 sha_;
  std::uint8_t h_[32] = {};  // SHA-512(R || A || M) mod L
  std::int64_t d_[16] = {}, d2_[16] = {}, sqrt_m1_[16] = {};
  Point base_{}, minus_key_{}, acc_{};
  int bit_ = 255;
};

}  // namespace walkreach::canopen

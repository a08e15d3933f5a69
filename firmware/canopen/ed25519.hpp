// Ed25519 signature verification (RFC 8032 5.1.7), written for the firmware: fixed
// storage, no heap, and incremental — step() does a bounded amount of work, so checking a
// 256 KiB table never stretches a 5 ms tick (docs/can.md "Signature"). Tested against
// libsodium (tests/can/ed25519_test.cpp), which the host uses to sign.
//
// Checks: S < L, A and R decode as points (A canonical), and the group equation
// [S]B = R + [SHA-512(R || A || M)]A by comparing the encoding of [S]B - [h]A with R.
// Not checked (libsodium does): small-order A or R — A is the controller's own trusted key.
#pragma once

#include <cstddef>
#include <cstdint>

#include "firmware/canopen/sha512.hpp"

namespace walkreach::canopen {

inline constexpr std::size_t kEd25519PublicKeyBytes = 32;
inline constexpr std::size_t kEd25519SignatureBytes = 64;

enum class VerifyStatus : std::uint8_t { pending = 0, valid = 1, invalid = 2 };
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
  // One bounded piece of work (one field inversion, 16 KiB of hashing or 32 bits of the
  // double scalar multiplication).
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

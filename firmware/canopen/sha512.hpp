// SHA-512 (FIPS 180-4), incremental, for Ed25519 verification of flashed tables. No heap.
#pragma once

#include <cstddef>
#include <cstdint>

namespace walkreach::canopen {

class Sha512 {
 public:
  Sha512() { reset(); }
  void reset();
  void update(const std::uint8_t* data, std::size_t size);
  void finish(std::uint8_t digest[64]);

 private:
  void block(const std::uint8_t* p);
  std::uint64_t h_[8];
  std::uint8_t buffer_[128];
  std::size_t buffered_ = 0;
  std::uint64_t total_ = 0;  // [bytes]
};

}  // namespace walkreach::canopen

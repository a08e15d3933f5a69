#include "firmware/canopen/bus_load.hpp"

namespace walkreach::canopen {

std::uint32_t exact_frame_bits(const CanFrame& frame) {
  // Bits subject to stuffing: SOF, 11-bit id, RTR, IDE, r0, DLC, data, CRC-15.
  std::uint8_t bits[1 + 11 + 3 + 4 + 64 + 15];
  int n = 0;
  bits[n++] = 0;  // SOF (dominant)
  for (int i = 10; i >= 0; --i) bits[n++] = static_cast<std::uint8_t>((frame.id >> i) & 1u);
  bits[n++] = frame.remote ? 1 : 0;  // RTR
  bits[n++] = 0;                     // IDE: base format
  bits[n++] = 0;                     // r0
  const std::uint8_t dlc = frame.dlc > 8 ? 8 : frame.dlc;
  for (int i = 3; i >= 0; --i) bits[n++] = static_cast<std::uint8_t>((dlc >> i) & 1u);
  if (!frame.remote)
    for (int b = 0; b < dlc; ++b)
      for (int i = 7; i >= 0; --i) bits[n++] = static_cast<std::uint8_t>((frame.data[b] >> i) & 1u);
  // CRC-15, polynomial 0x4599 (ISO 11898-1 10.4.2.6), over SOF .. data.
  std::uint16_t crc = 0;
  for (int i = 0; i < n; ++i) {
    const bool next = bits[i] ^ ((crc >> 14) & 1u);
    crc = static_cast<std::uint16_t>((crc << 1) & 0x7FFF);
    if (next) crc ^= 0x4599;
  }
  for (int i = 14; i >= 0; --i) bits[n++] = static_cast<std::uint8_t>((crc >> i) & 1u);
  // Stuffing: after five equal bits a complementary bit is inserted; it starts a new run.
  std::uint32_t stuffed = 0;
  int run = 0;
  std::uint8_t last = 2;
  for (int i = 0; i < n; ++i) {
    if (bits[i] == last) {
      ++run;
    } else {
      last = bits[i];
      run = 1;
    }
    if (run == 5) {
      ++stuffed;
      last = static_cast<std::uint8_t>(!last);
      run = 1;
    }
  }
  return static_cast<std::uint32_t>(n) + stuffed + 13u;  // + CRC del, ACK slot, ACK del, EOF 7, IFS 3
}

}  // namespace walkreach::canopen

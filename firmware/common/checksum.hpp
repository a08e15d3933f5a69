// Checksums and hashes used by tables and frames.
#pragma once

#include <cstddef>
#include <cstdint>

namespace walkreach {

// CRC-32 (IEEE 802.3, reflected, polynomial 0xEDB88320, init and final xor 0xFFFFFFFF):
// the same value zlib's crc32() gives. `crc` continues a previous call.
std::uint32_t crc32(const void* data, std::size_t size, std::uint32_t crc = 0);

// 64-bit FNV-1a. Identifies the robot model a table was made for (the model hash).
inline constexpr std::uint64_t kFnv1a64Offset = 0xcbf29ce484222325ull;
std::uint64_t fnv1a64(const void* data, std::size_t size, std::uint64_t hash = kFnv1a64Offset);

}  // namespace walkreach

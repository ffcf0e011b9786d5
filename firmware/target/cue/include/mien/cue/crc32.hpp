// CRC-32 as in zlib, PNG and Ethernet (IEEE 802.3: reflected polynomial
// 0xEDB88320, initial value and final xor 0xFFFFFFFF; "123456789" ->
// 0xCBF43926). A 16-entry nibble table: 64 bytes of flash instead of 1 KiB.
#pragma once
#include <cstddef>
#include <cstdint>

namespace mien::cue {

// Continue a CRC over more bytes: crc32_update(crc32_update(0, a), b) ==
// crc32 of a then b. Start with 0.
std::uint32_t crc32_update(std::uint32_t crc, const std::uint8_t* data, std::size_t size);
inline std::uint32_t crc32(const std::uint8_t* data, std::size_t size) { return crc32_update(0, data, size); }

}  // namespace mien::cue

#pragma once
// CRC-32C (Castagnoli polynomial 0x1EDC6F41, reflected 0x82F63B78; RFC 3720 appendix B.4), the
// block checksum of ray tables: cheap enough to verify a table block on its first touch (the
// SSE 4.2 crc32 instruction, about 8 GB/s on one core; a table-driven loop elsewhere). It
// detects corruption (every burst of up to 32 bits, every odd number of flipped bits), not
// tampering: that is what the bundle's SHA-256 manifest is for.
#include <cstddef>
#include <cstdint>
#include <string_view>

namespace floorcast::core {

// Continues a CRC: crc32c(b, crc32c(a)) == crc32c(a + b). Start from 0.
std::uint32_t crc32c(const void* data, std::size_t size, std::uint32_t crc = 0);
inline std::uint32_t crc32c(std::string_view s, std::uint32_t crc = 0) {
  return crc32c(s.data(), s.size(), crc);
}

}  // namespace floorcast::core

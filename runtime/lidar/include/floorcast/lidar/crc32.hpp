#pragma once
// CRC-32 as in IEEE 802.3 / zlib / PNG: polynomial 0x04C11DB7 reflected (0xEDB88320), initial
// value and final XOR 0xFFFFFFFF; check value crc32("123456789") = 0xCBF43926. Table-driven,
// one byte per step (Sarwate 1988); the table is built at compile time.
#include <cstdint>
#include <span>

namespace floorcast::lidar {

std::uint32_t crc32(std::span<const std::uint8_t> bytes);

}  // namespace floorcast::lidar

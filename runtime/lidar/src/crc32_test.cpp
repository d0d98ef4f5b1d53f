#include "floorcast/lidar/crc32.hpp"

#include <gtest/gtest.h>

#include <string_view>

namespace floorcast::lidar {
namespace {

std::uint32_t crc_of(std::string_view s) {
  return crc32({reinterpret_cast<const std::uint8_t*>(s.data()), s.size()});
}

TEST(Crc32, CheckValuesOfTheIeeePolynomial) {
  EXPECT_EQ(crc_of("123456789"), 0xCBF43926u);  // the catalogued check value of CRC-32/ISO-HDLC
  EXPECT_EQ(crc_of(""), 0x00000000u);
  EXPECT_EQ(crc_of("The quick brown fox jumps over the lazy dog"), 0x414FA339u);
}

}  // namespace
}  // namespace floorcast::lidar

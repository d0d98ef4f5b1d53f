#include "floorcast/core/crc32c.hpp"

#include <gtest/gtest.h>

#include <string>

namespace floorcast::core {
namespace {

TEST(Crc32c, KnownVectors) {
  // RFC 3720 B.4 and the common check value of "123456789".
  EXPECT_EQ(crc32c("123456789"), 0xE3069283u);
  EXPECT_EQ(crc32c(std::string(32, '\0')), 0x8A9136AAu);
  EXPECT_EQ(crc32c(std::string(32, '\xff')), 0x62A8AB43u);
  EXPECT_EQ(crc32c(""), 0u);
}

TEST(Crc32c, ContinuesAcrossPieces) {
  const std::string s = "a ray table block, cut anywhere, hashes the same";
  for (std::size_t cut = 0; cut <= s.size(); ++cut)
    ASSERT_EQ(crc32c(s.substr(cut), crc32c(s.substr(0, cut))), crc32c(s)) << cut;
}

TEST(Crc32c, EveryFlippedBitChangesIt) {
  std::string s(1000, 'x');
  const std::uint32_t good = crc32c(s);
  for (std::size_t bit = 0; bit < s.size() * 8; bit += 37) {
    s[bit / 8] = char(s[bit / 8] ^ (1 << (bit % 8)));
    ASSERT_NE(crc32c(s), good) << bit;
    s[bit / 8] = char(s[bit / 8] ^ (1 << (bit % 8)));
  }
}

}  // namespace
}  // namespace floorcast::core

#include "floorcast/lidar/udp_scan.hpp"

#include <gtest/gtest.h>

#include <vector>

#include "floorcast/core/error.hpp"
#include "floorcast/lidar/crc32.hpp"

namespace floorcast::lidar {
namespace {

io::Scan make_scan(std::size_t n) {
  io::Scan s(n);
  for (std::size_t i = 0; i < n; ++i)
    s.push(float(i) * 0.01f - 3.0f, float(i) * 0.001f, std::uint8_t(i & 63));
  return s;
}

std::vector<std::vector<std::uint8_t>> datagrams_of(const io::Scan& s, std::uint32_t seq = 7) {
  std::vector<std::vector<std::uint8_t>> out;
  std::array<std::uint8_t, kMaxDatagramSize> buf{};
  encode_scan(s, 0xABCD1234, seq, 123456789012, buf,
              [&](std::span<const std::uint8_t> d) { out.emplace_back(d.begin(), d.end()); });
  return out;
}

TEST(UdpScanFormat, HeaderBytesAreAsDocumented) {
  const auto d = datagrams_of(make_scan(2));
  ASSERT_EQ(d.size(), 1u);
  const auto& b = d[0];
  ASSERT_EQ(b.size(), 32u + 2 * 9 + 4);
  EXPECT_EQ(std::vector<std::uint8_t>(b.begin(), b.begin() + 8),
            (std::vector<std::uint8_t>{'F', 'C', 'S', 'C', 1, 0, 1, 0}));
  EXPECT_EQ(b[8], 0x34);  // session, little-endian
  EXPECT_EQ(b[11], 0xAB);
  EXPECT_EQ(b[12], 7);  // sequence
  EXPECT_EQ(b[24], 2);  // beam count
  EXPECT_EQ(b[28], 2);  // beams here
  const std::uint32_t crc = b[50] | b[51] << 8 | b[52] << 16 | std::uint32_t(b[53]) << 24;
  EXPECT_EQ(crc, crc32({b.data(), 50}));
}

TEST(UdpScanFormat, SplitsBelow1400BytesAndRoundTrips) {
  const io::Scan s = make_scan(360);
  const auto d = datagrams_of(s);
  ASSERT_EQ(d.size(), 3u);  // 151 + 151 + 58
  std::vector<float> range(360, -1.0f);
  for (const auto& g : d) {
    EXPECT_LE(g.size(), kMaxDatagramSize);
    const ParsedPacket p = parse_scan_datagram(g);
    ASSERT_EQ(p.status, PacketStatus::Ok);
    EXPECT_EQ(p.header.beam_count, 360);
    EXPECT_EQ(p.header.device_time_ns, 123456789012);
    for (std::size_t i = 0; i < p.header.fragment_beams; ++i) {
      range[p.header.first_beam + i] = load_f32(p.ranges.data() + 4 * i);
      EXPECT_EQ(load_f32(p.bearings.data() + 4 * i), s.bearing_rad[p.header.first_beam + i]);
      EXPECT_EQ(p.qualities[i], s.quality[p.header.first_beam + i]);
    }
  }
  for (std::size_t i = 0; i < 360; ++i) EXPECT_EQ(range[i], s.range_m[i]);
}

TEST(UdpScanFormat, RefusesWhatIsNotOurs) {
  const auto good = datagrams_of(make_scan(200))[1];
  ASSERT_EQ(parse_scan_datagram(good).status, PacketStatus::Ok);
  auto b = good;
  b[0] = 'X';
  EXPECT_EQ(parse_scan_datagram(b).status, PacketStatus::BadMagic);
  b = good;
  b[4] = 2;
  EXPECT_EQ(parse_scan_datagram(b).status, PacketStatus::BadVersion);
  b = good;
  b[40] ^= 1;
  EXPECT_EQ(parse_scan_datagram(b).status, PacketStatus::BadCrc);
  b = good;
  b.pop_back();
  EXPECT_EQ(parse_scan_datagram(b).status, PacketStatus::BadSize);
  EXPECT_EQ(parse_scan_datagram(std::vector<std::uint8_t>(10)).status, PacketStatus::BadSize);
  EXPECT_EQ(parse_scan_datagram(std::vector<std::uint8_t>(36 + 9 * 152)).status,
            PacketStatus::BadSize);
}

TEST(UdpScanFormat, RefusesALayoutThatDisagreesWithTheBeamCount) {
  auto b = datagrams_of(make_scan(200))[1];
  b[26] = 0;  // first beam 0 in fragment 1
  const std::size_t body = b.size() - 4;
  const std::uint32_t c = crc32({b.data(), body});
  for (int i = 0; i < 4; ++i) b[body + i] = std::uint8_t(c >> (8 * i));
  EXPECT_EQ(parse_scan_datagram(b).status, PacketStatus::BadLayout);
}

TEST(UdpScanFormat, RefusesEmptyAndHugeRevolutions) {
  std::array<std::uint8_t, kMaxDatagramSize> buf{};
  EXPECT_THROW(encode_scan_fragment(io::Scan{}, 1, 1, 0, 0, buf), core::Error);
  EXPECT_THROW(encode_scan_fragment(make_scan(kMaxScanBeams + 1), 1, 1, 0, 0, buf), core::Error);
}

}  // namespace
}  // namespace floorcast::lidar

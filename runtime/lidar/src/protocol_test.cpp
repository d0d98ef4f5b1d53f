// Byte-exact fixtures of the Slamtec RPLIDAR protocol document (requests, the three response
// descriptors, the GET_INFO / GET_HEALTH payloads, measurement nodes).
#include "floorcast/lidar/protocol.hpp"

#include <gtest/gtest.h>

#include <numbers>
#include <vector>

#include "floorcast/core/error.hpp"

namespace floorcast::lidar {
namespace {

using Bytes = std::vector<std::uint8_t>;
template <std::size_t N>
Bytes bytes(const std::array<std::uint8_t, N>& a) {
  return Bytes(a.begin(), a.end());
}

TEST(RplidarProtocol, RequestsAreA5AndTheCommand) {
  EXPECT_EQ(bytes(encode_request(Command::Scan)), (Bytes{0xA5, 0x20}));
  EXPECT_EQ(bytes(encode_request(Command::Stop)), (Bytes{0xA5, 0x25}));
  EXPECT_EQ(bytes(encode_request(Command::Reset)), (Bytes{0xA5, 0x40}));
  EXPECT_EQ(bytes(encode_request(Command::GetHealth)), (Bytes{0xA5, 0x52}));
  EXPECT_EQ(bytes(encode_request(Command::GetInfo)), (Bytes{0xA5, 0x50}));
}

TEST(RplidarProtocol, DescriptorsOfTheProtocolDocument) {
  const Bytes scan{0xA5, 0x5A, 0x05, 0x00, 0x00, 0x40, 0x81};
  const Bytes info{0xA5, 0x5A, 0x14, 0x00, 0x00, 0x00, 0x04};
  const Bytes health{0xA5, 0x5A, 0x03, 0x00, 0x00, 0x00, 0x06};
  EXPECT_EQ(bytes(encode_descriptor(kScanDescriptor)), scan);
  EXPECT_EQ(bytes(encode_descriptor(kInfoDescriptor)), info);
  EXPECT_EQ(bytes(encode_descriptor(kHealthDescriptor)), health);
  EXPECT_EQ(decode_descriptor(std::span<const std::uint8_t, 7>(scan.data(), 7)), kScanDescriptor);
  EXPECT_EQ(decode_descriptor(std::span<const std::uint8_t, 7>(info.data(), 7)), kInfoDescriptor);
  EXPECT_EQ(decode_descriptor(std::span<const std::uint8_t, 7>(health.data(), 7)),
            kHealthDescriptor);
}

TEST(RplidarProtocol, DescriptorLengthIs30BitsAndModeTheTop2) {
  const Descriptor d{0x3FFFFFFF, SendMode::Multiple, 0x82};
  const auto b = encode_descriptor(d);
  EXPECT_EQ(bytes(b), (Bytes{0xA5, 0x5A, 0xFF, 0xFF, 0xFF, 0x7F, 0x82}));
  EXPECT_EQ(decode_descriptor(b), d);
}

TEST(RplidarProtocol, DescriptorRefusesBadSyncAndMode) {
  const std::array<std::uint8_t, 7> bad_sync{0xA5, 0x5B, 5, 0, 0, 0x40, 0x81};
  const std::array<std::uint8_t, 7> bad_mode{0xA5, 0x5A, 5, 0, 0, 0x80, 0x81};
  EXPECT_THROW(decode_descriptor(bad_sync), core::Error);
  EXPECT_THROW(decode_descriptor(bad_mode), core::Error);
}

TEST(RplidarProtocol, InfoPayload) {
  DeviceInfo info;
  info.model = 0x18;
  info.firmware_major = 1;
  info.firmware_minor = 29;
  info.hardware = 7;
  for (std::size_t i = 0; i < 16; ++i) info.serial[i] = std::uint8_t(0xA0 + i);
  const auto b = encode_info(info);
  EXPECT_EQ(b[0], 0x18);
  EXPECT_EQ(b[1], 29);  // firmware minor first: the u16 version is little-endian major.minor
  EXPECT_EQ(b[2], 1);
  EXPECT_EQ(b[3], 7);
  EXPECT_EQ(b[4], 0xA0);
  EXPECT_EQ(b[19], 0xAF);
  EXPECT_EQ(decode_info(b), info);
  EXPECT_EQ(info.serial_hex(), "A0A1A2A3A4A5A6A7A8A9AAABACADAEAF");
}

TEST(RplidarProtocol, HealthPayload) {
  const std::array<std::uint8_t, 3> error{0x02, 0x05, 0x80};
  EXPECT_EQ(decode_health(error), (Health{HealthStatus::Error, 0x8005}));
  EXPECT_EQ(encode_health({HealthStatus::Error, 0x8005}), error);
  const std::array<std::uint8_t, 3> good{0, 0, 0};
  EXPECT_EQ(decode_health(good).status, HealthStatus::Good);
  const std::array<std::uint8_t, 3> bad{3, 0, 0};
  EXPECT_THROW(decode_health(bad), core::Error);
  EXPECT_STREQ(to_string(HealthStatus::Warning), "warning");
}

TEST(RplidarProtocol, NodeFixtures) {
  // Start node: quality 15, 0.5 deg (q6 32), 1000 mm (q2 4000).
  const Node start{true, 15, 32, 4000};
  const std::array<std::uint8_t, 5> start_bytes{0x3D, 0x41, 0x00, 0xA0, 0x0F};
  EXPECT_EQ(encode_node(start), start_bytes);
  EXPECT_EQ(decode_node(start_bytes), start);
  EXPECT_DOUBLE_EQ(start.angle_deg(), 0.5);
  EXPECT_DOUBLE_EQ(start.distance_m(), 1.0);
  // Ordinary node: quality 47, 359.984375 deg (q6 23039), no return.
  const Node last{false, 47, 23039, 0};
  const std::array<std::uint8_t, 5> last_bytes{0xBE, 0xFF, 0xB3, 0x00, 0x00};
  EXPECT_EQ(encode_node(last), last_bytes);
  EXPECT_EQ(decode_node(last_bytes), last);
}

TEST(RplidarProtocol, BrokenNodesAreRefused) {
  EXPECT_FALSE(decode_node(std::array<std::uint8_t, 5>{0x3F, 0x41, 0, 0, 0}));     // S == !S == 1
  EXPECT_FALSE(decode_node(std::array<std::uint8_t, 5>{0x3C, 0x41, 0, 0, 0}));     // S == !S == 0
  EXPECT_FALSE(decode_node(std::array<std::uint8_t, 5>{0x3D, 0x40, 0, 0, 0}));     // C == 0
  EXPECT_FALSE(decode_node(std::array<std::uint8_t, 5>{0x3D, 0x01, 0xB4, 0, 0}));  // 360 deg
}

TEST(RplidarProtocol, ParserResynchronisesByDroppingOneByteAtATime) {
  std::vector<std::uint8_t> stream;
  const auto put = [&](const Node& n) {
    const auto b = encode_node(n);
    stream.insert(stream.end(), b.begin(), b.end());
  };
  put({true, 10, 0, 100});
  stream.push_back(0x00);  // a lost byte's neighbour: three stray bytes
  stream.push_back(0x00);
  stream.push_back(0x00);
  put({false, 11, 64, 200});
  put({false, 12, 128, 300});
  std::vector<Node> got;
  NodeParser parser;
  // Fed in awkward pieces, as a serial port hands them over.
  for (std::size_t i = 0; i < stream.size(); i += 3)
    parser.feed(std::span(stream).subspan(i, std::min<std::size_t>(3, stream.size() - i)),
                [&](const Node& n) { got.push_back(n); });
  ASSERT_EQ(got.size(), 3u);
  EXPECT_EQ(got[1], (Node{false, 11, 64, 200}));
  EXPECT_EQ(got[2].distance_q2, 300);
  EXPECT_EQ(parser.dropped_bytes(), 3u);
}

TEST(RplidarProtocol, BearingIsCounterClockwise) {
  EXPECT_FLOAT_EQ(bearing_rad_of(0), 0.0f);
  EXPECT_FLOAT_EQ(bearing_rad_of(90 * 64), float(-std::numbers::pi / 2));  // 90 cw = right
  EXPECT_FLOAT_EQ(bearing_rad_of(270 * 64), float(std::numbers::pi / 2));  // 270 cw = left
  EXPECT_FLOAT_EQ(bearing_rad_of(180 * 64), float(-std::numbers::pi));     // [-pi, pi)
}

}  // namespace
}  // namespace floorcast::lidar

#include "floorcast/lidar/protocol.hpp"

#include <cmath>
#include <numbers>

#include "floorcast/core/error.hpp"

namespace floorcast::lidar {

std::array<std::uint8_t, 2> encode_request(Command c) { return {kSyncByte, std::uint8_t(c)}; }

std::array<std::uint8_t, kDescriptorSize> encode_descriptor(const Descriptor& d) {
  const std::uint32_t word = (d.length & 0x3FFFFFFFu) | (std::uint32_t(d.mode) << 30);
  return {kSyncByte,
          kDescriptorSync2,
          std::uint8_t(word),
          std::uint8_t(word >> 8),
          std::uint8_t(word >> 16),
          std::uint8_t(word >> 24),
          d.type};
}

Descriptor decode_descriptor(std::span<const std::uint8_t, kDescriptorSize> b) {
  if (b[0] != kSyncByte || b[1] != kDescriptorSync2)
    core::fail("RPLIDAR response descriptor: expected A5 5A, got ", unsigned(b[0]), " ",
               unsigned(b[1]));
  const std::uint32_t word = std::uint32_t(b[2]) | std::uint32_t(b[3]) << 8 |
                             std::uint32_t(b[4]) << 16 | std::uint32_t(b[5]) << 24;
  const std::uint32_t mode = word >> 30;
  if (mode > 1) core::fail("RPLIDAR response descriptor: send mode ", mode, " (expected 0 or 1)");
  return {word & 0x3FFFFFFFu, SendMode(mode), b[6]};
}

std::string DeviceInfo::serial_hex() const {
  static constexpr char kHex[] = "0123456789ABCDEF";
  std::string s;
  for (const auto v : serial) {
    s.push_back(kHex[v >> 4]);
    s.push_back(kHex[v & 15]);
  }
  return s;
}

std::array<std::uint8_t, kInfoSize> encode_info(const DeviceInfo& info) {
  std::array<std::uint8_t, kInfoSize> b{};
  b[0] = info.model;
  b[1] = info.firmware_minor;
  b[2] = info.firmware_major;
  b[3] = info.hardware;
  for (std::size_t i = 0; i < 16; ++i) b[4 + i] = info.serial[i];
  return b;
}

DeviceInfo decode_info(std::span<const std::uint8_t, kInfoSize> b) {
  DeviceInfo info;
  info.model = b[0];
  info.firmware_minor = b[1];
  info.firmware_major = b[2];
  info.hardware = b[3];
  for (std::size_t i = 0; i < 16; ++i) info.serial[i] = b[4 + i];
  return info;
}

const char* to_string(HealthStatus s) {
  switch (s) {
    case HealthStatus::Good:
      return "good";
    case HealthStatus::Warning:
      return "warning";
    case HealthStatus::Error:
      return "error";
  }
  return "?";
}

std::array<std::uint8_t, kHealthSize> encode_health(const Health& h) {
  return {std::uint8_t(h.status), std::uint8_t(h.error_code), std::uint8_t(h.error_code >> 8)};
}

Health decode_health(std::span<const std::uint8_t, kHealthSize> b) {
  if (b[0] > 2)
    core::fail("RPLIDAR health: status ", unsigned(b[0]), " (expected 0 good, 1 warning, 2 error)");
  return {HealthStatus(b[0]), std::uint16_t(b[1] | b[2] << 8)};
}

std::array<std::uint8_t, kNodeSize> encode_node(const Node& n) {
  const std::uint8_t s = n.start ? 1 : 0;
  const std::uint16_t a = n.angle_q6 & 0x7FFF;
  return {std::uint8_t((n.quality & 0x3F) << 2 | (s ^ 1) << 1 | s),
          std::uint8_t((a & 0x7F) << 1 | 1), std::uint8_t(a >> 7), std::uint8_t(n.distance_q2),
          std::uint8_t(n.distance_q2 >> 8)};
}

std::optional<Node> decode_node(std::span<const std::uint8_t, kNodeSize> b) {
  const unsigned s = b[0] & 1, not_s = (b[0] >> 1) & 1;
  if (s == not_s || (b[1] & 1) == 0) return std::nullopt;
  const auto angle = std::uint16_t(b[2] << 7 | b[1] >> 1);
  if (angle >= kFullTurnQ6) return std::nullopt;
  return Node{s == 1, std::uint8_t(b[0] >> 2), angle, std::uint16_t(b[3] | b[4] << 8)};
}

float bearing_rad_of(std::uint16_t angle_q6) {
  // Clockwise a in [0, 360) is counter-clockwise -a; wrapped into [-180, 180) degrees.
  int ccw = -int(angle_q6);
  if (ccw < -int(kFullTurnQ6) / 2) ccw += kFullTurnQ6;
  return float(ccw * (std::numbers::pi / (180.0 * 64.0)));
}

}  // namespace floorcast::lidar

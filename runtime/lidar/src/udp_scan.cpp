#include "floorcast/lidar/udp_scan.hpp"

#include <bit>
#include <cmath>
#include <cstring>

#include "floorcast/core/error.hpp"
#include "floorcast/lidar/crc32.hpp"

namespace floorcast::lidar {
namespace {

void put16(std::uint8_t* p, std::uint16_t v) {
  p[0] = std::uint8_t(v);
  p[1] = std::uint8_t(v >> 8);
}
void put32(std::uint8_t* p, std::uint32_t v) {
  for (int i = 0; i < 4; ++i) p[i] = std::uint8_t(v >> (8 * i));
}
void put64(std::uint8_t* p, std::uint64_t v) {
  for (int i = 0; i < 8; ++i) p[i] = std::uint8_t(v >> (8 * i));
}
std::uint16_t get16(const std::uint8_t* p) { return std::uint16_t(p[0] | p[1] << 8); }
std::uint32_t get32(const std::uint8_t* p) {
  return std::uint32_t(p[0]) | std::uint32_t(p[1]) << 8 | std::uint32_t(p[2]) << 16 |
         std::uint32_t(p[3]) << 24;
}
std::uint64_t get64(const std::uint8_t* p) {
  return std::uint64_t(get32(p)) | std::uint64_t(get32(p + 4)) << 32;
}

}  // namespace

float load_f32(const std::uint8_t* p) { return std::bit_cast<float>(get32(p)); }

std::size_t fragment_count_for(std::size_t beams) {
  return (beams + kBeamsPerFragment - 1) / kBeamsPerFragment;
}

std::size_t encode_scan_fragment(const io::Scan& scan, std::uint32_t session,
                                 std::uint32_t sequence, std::int64_t device_time_ns,
                                 std::size_t index, std::span<std::uint8_t, kMaxDatagramSize> out) {
  const std::size_t beams = scan.size();
  if (beams == 0 || beams > kMaxScanBeams)
    core::fail("UDP scan packet: a revolution of ", beams, " beams (expected 1..", kMaxScanBeams,
               ")");
  if (scan.bearing_rad.size() != beams || scan.quality.size() != beams)
    core::fail("UDP scan packet: bearing, range and quality arrays differ in length");
  const std::size_t count = fragment_count_for(beams);
  if (index >= count) core::fail("UDP scan packet: fragment ", index, " of ", count);
  const std::size_t first = index * kBeamsPerFragment;
  const std::size_t k = std::min(kBeamsPerFragment, beams - first);
  std::uint8_t* p = out.data();
  std::memcpy(p, kScanMagic.data(), 4);
  p[4] = kScanFormatVersion;
  p[5] = std::uint8_t(index);
  p[6] = std::uint8_t(count);
  p[7] = 0;
  put32(p + 8, session);
  put32(p + 12, sequence);
  put64(p + 16, std::uint64_t(device_time_ns));
  put16(p + 24, std::uint16_t(beams));
  put16(p + 26, std::uint16_t(first));
  put16(p + 28, std::uint16_t(k));
  put16(p + 30, 0);
  std::uint8_t* b = p + kScanHeaderSize;
  std::uint8_t* r = b + 4 * k;
  std::uint8_t* q = r + 4 * k;
  for (std::size_t i = 0; i < k; ++i) {
    put32(b + 4 * i, std::bit_cast<std::uint32_t>(scan.bearing_rad[first + i]));
    put32(r + 4 * i, std::bit_cast<std::uint32_t>(scan.range_m[first + i]));
    q[i] = scan.quality[first + i];
  }
  const std::size_t body = kScanHeaderSize + kBytesPerBeam * k;
  put32(p + body, crc32({p, body}));
  return body + kScanCrcSize;
}

const char* to_string(PacketStatus s) {
  switch (s) {
    case PacketStatus::Ok:
      return "ok";
    case PacketStatus::BadSize:
      return "bad size";
    case PacketStatus::BadMagic:
      return "bad magic";
    case PacketStatus::BadVersion:
      return "bad version";
    case PacketStatus::BadCrc:
      return "bad CRC";
    case PacketStatus::BadLayout:
      return "bad layout";
  }
  return "?";
}

ParsedPacket parse_scan_datagram(std::span<const std::uint8_t> bytes) {
  ParsedPacket out;
  const std::size_t n = bytes.size();
  if (n < kScanHeaderSize + kScanCrcSize || n > kMaxDatagramSize ||
      (n - kScanHeaderSize - kScanCrcSize) % kBytesPerBeam != 0)
    return out;
  const std::uint8_t* p = bytes.data();
  if (std::memcmp(p, kScanMagic.data(), 4) != 0) {
    out.status = PacketStatus::BadMagic;
    return out;
  }
  if (p[4] != kScanFormatVersion) {
    out.status = PacketStatus::BadVersion;
    return out;
  }
  const std::size_t body = n - kScanCrcSize;
  if (crc32({p, body}) != get32(p + body)) {
    out.status = PacketStatus::BadCrc;
    return out;
  }
  auto& h = out.header;
  h.fragment_index = p[5];
  h.fragment_count = p[6];
  h.session = get32(p + 8);
  h.sequence = get32(p + 12);
  h.device_time_ns = std::int64_t(get64(p + 16));
  h.beam_count = get16(p + 24);
  h.first_beam = get16(p + 26);
  h.fragment_beams = get16(p + 28);
  out.status = PacketStatus::BadLayout;
  const std::size_t k = (n - kScanHeaderSize - kScanCrcSize) / kBytesPerBeam;
  if (p[7] != 0 || get16(p + 30) != 0 || h.beam_count == 0 || h.fragment_beams != k ||
      h.fragment_count != fragment_count_for(h.beam_count) ||
      h.fragment_index >= h.fragment_count ||
      h.first_beam != std::size_t(h.fragment_index) * kBeamsPerFragment ||
      k != std::min(kBeamsPerFragment, std::size_t(h.beam_count) - h.first_beam))
    return out;
  const std::uint8_t* b = p + kScanHeaderSize;
  const std::uint8_t* r = b + 4 * k;
  for (std::size_t i = 0; i < k; ++i) {
    const float bearing = load_f32(b + 4 * i), range = load_f32(r + 4 * i);
    if (!std::isfinite(bearing) || !std::isfinite(range) || range < 0.0f) return out;
  }
  out.bearings = {b, 4 * k};
  out.ranges = {r, 4 * k};
  out.qualities = {r + 4 * k, k};
  out.status = PacketStatus::Ok;
  return out;
}

}  // namespace floorcast::lidar

#pragma once
// The UDP scan packet (ours; docs/formats.md "UDP scan packets"): one LIDAR revolution split
// into datagrams of at most kMaxDatagramSize bytes (below a 1500-byte Ethernet MTU with the IP
// and UDP headers and room for a VPN), each self-contained and checked by its own CRC-32, so a
// corrupted fragment costs one revolution and nothing else.
//
// Datagram, little-endian:
//   0  magic "FCSC"            4  version (1)           5  fragment index  6  fragment count
//   7  reserved (0)            8  session (u32, random per bridge run)
//  12  sequence (u32, the bridge's revolution counter)
//  16  device time (i64 ns, the bridge's clock when the revolution ended)
//  24  beam count (u16, of the revolution)   26  first beam (u16)   28  beams here k (u16)
//  30  reserved (u16, 0)
//  32  bearing f32[k] (rad, counter-clockwise LIDAR frame)  then range f32[k] (m, 0 = no return)
//      then quality u8[k]
//  32 + 9k  CRC-32 (IEEE) of bytes 0 .. 32 + 9k - 1
// Fragment i holds beams [i * kBeamsPerFragment, min((i + 1) * kBeamsPerFragment, beam count)):
// the layout is fixed by the beam count, and a fragment that disagrees is refused.
#include <array>
#include <cstddef>
#include <cstdint>
#include <span>

#include "floorcast/io/scan.hpp"

namespace floorcast::lidar {

inline constexpr std::array<std::uint8_t, 4> kScanMagic{'F', 'C', 'S', 'C'};
inline constexpr std::uint8_t kScanFormatVersion = 1;
inline constexpr std::size_t kScanHeaderSize = 32;
inline constexpr std::size_t kScanCrcSize = 4;
inline constexpr std::size_t kBytesPerBeam = 9;
inline constexpr std::size_t kMaxDatagramSize = 1400;
inline constexpr std::size_t kBeamsPerFragment =
    (kMaxDatagramSize - kScanHeaderSize - kScanCrcSize) / kBytesPerBeam;  // 151
inline constexpr std::size_t kMaxFragments = 255;
inline constexpr std::size_t kMaxScanBeams = kBeamsPerFragment * kMaxFragments;  // 38505

struct ScanPacketHeader {
  std::uint8_t fragment_index = 0, fragment_count = 0;
  std::uint32_t session = 0, sequence = 0;
  std::int64_t device_time_ns = 0;
  std::uint16_t beam_count = 0, first_beam = 0, fragment_beams = 0;
};

std::size_t fragment_count_for(std::size_t beams);

// Writes fragment `index` of `scan` into `out`; returns its size. Throws floorcast::core::Error
// when the scan has no beams, more than kMaxScanBeams, or index is out of range.
std::size_t encode_scan_fragment(const io::Scan& scan, std::uint32_t session,
                                 std::uint32_t sequence, std::int64_t device_time_ns,
                                 std::size_t index, std::span<std::uint8_t, kMaxDatagramSize> out);

// Every datagram of `scan`, in order, through send(std::span<const std::uint8_t>).
template <class Send>
void encode_scan(const io::Scan& scan, std::uint32_t session, std::uint32_t sequence,
                 std::int64_t device_time_ns, std::span<std::uint8_t, kMaxDatagramSize> buffer,
                 Send&& send) {
  const std::size_t n = fragment_count_for(scan.size());
  for (std::size_t i = 0; i < n; ++i) {
    const std::size_t size =
        encode_scan_fragment(scan, session, sequence, device_time_ns, i, buffer);
    send(std::span<const std::uint8_t>(buffer.data(), size));
  }
}

enum class PacketStatus {
  Ok,
  BadSize,  // shorter than a header + CRC, longer than kMaxDatagramSize, or not 36 + 9k
  BadMagic,
  BadVersion,
  BadCrc,
  BadLayout,  // fragment fields disagree with the beam count, reserved bytes set, a bad value
};
const char* to_string(PacketStatus s);

struct ParsedPacket {
  PacketStatus status = PacketStatus::BadSize;
  ScanPacketHeader header;
  std::span<const std::uint8_t> bearings, ranges, qualities;  // 4k, 4k and k bytes
};

// Checks everything a datagram says about itself (size, magic, version, CRC, layout, finite
// non-negative ranges, finite bearings). Never throws; allocates nothing.
ParsedPacket parse_scan_datagram(std::span<const std::uint8_t> bytes);

float load_f32(const std::uint8_t* p);

}  // namespace floorcast::lidar

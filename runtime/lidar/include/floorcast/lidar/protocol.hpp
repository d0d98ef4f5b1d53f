#pragma once
// The Slamtec RPLIDAR A1 serial protocol as pure functions (Slamtec, "RPLIDAR Interface
// Protocol and Application Notes", rev. 2.x: §"Request packets", §"Response packets", the
// SCAN, GET_INFO and GET_HEALTH sections). 115200 baud 8N1; all multi-byte fields are
// little-endian.
//
// Request: 0xA5, command (the commands used here carry no payload).
// Response descriptor (7 bytes): 0xA5 0x5A, a 32-bit word whose low 30 bits are the length of
// one response (or of each node, in multiple-response mode) and whose top 2 bits are the send
// mode (0 single response, 1 multiple responses), then the data type byte.
// Measurement node (5 bytes, the SCAN answer; data type 0x81, length 5, multiple mode):
//   byte 0: bit 0 start flag S (first node of a new revolution), bit 1 its inverse !S,
//           bits 2..7 quality (0..63)
//   byte 1: bit 0 check bit C (always 1), bits 1..7 angle_q6 bits 0..6
//   byte 2: angle_q6 bits 7..14            angle = angle_q6 / 64 degrees, clockwise seen from above
//   bytes 3-4: distance_q2                  distance = distance_q2 / 4 mm; 0 = no return
// The S/!S pair and the C bit are the only framing the node stream has: a node failing them
// means the reader is misaligned, and dropping one byte at a time finds the boundary again
// within five bytes (NodeParser).
#include <array>
#include <cstddef>
#include <cstdint>
#include <optional>
#include <span>
#include <string>

namespace floorcast::lidar {

inline constexpr std::uint8_t kSyncByte = 0xA5;
inline constexpr std::uint8_t kDescriptorSync2 = 0x5A;
inline constexpr std::size_t kDescriptorSize = 7;
inline constexpr std::size_t kNodeSize = 5;
inline constexpr std::size_t kInfoSize = 20;
inline constexpr std::size_t kHealthSize = 3;
inline constexpr unsigned kBaudRate = 115200;
// 10 bits per byte at 8N1: what the link carries at most (the parser's "line rate").
inline constexpr double kLineBytesPerSecond = kBaudRate / 10.0;

enum class Command : std::uint8_t {
  Scan = 0x20,
  Stop = 0x25,
  Reset = 0x40,
  GetInfo = 0x50,
  GetHealth = 0x52,
};

// The response data types of the protocol document.
inline constexpr std::uint8_t kTypeScan = 0x81;
inline constexpr std::uint8_t kTypeInfo = 0x04;
inline constexpr std::uint8_t kTypeHealth = 0x06;

std::array<std::uint8_t, 2> encode_request(Command c);

enum class SendMode : std::uint8_t { Single = 0, Multiple = 1 };

struct Descriptor {
  std::uint32_t length = 0;  // 30 bits
  SendMode mode = SendMode::Single;
  std::uint8_t type = 0;
  friend bool operator==(const Descriptor&, const Descriptor&) = default;
};

// The descriptors the A1 answers with (fixtures of the protocol document).
inline constexpr Descriptor kScanDescriptor{kNodeSize, SendMode::Multiple, kTypeScan};
inline constexpr Descriptor kInfoDescriptor{kInfoSize, SendMode::Single, kTypeInfo};
inline constexpr Descriptor kHealthDescriptor{kHealthSize, SendMode::Single, kTypeHealth};

std::array<std::uint8_t, kDescriptorSize> encode_descriptor(const Descriptor& d);
// Throws floorcast::core::Error unless the bytes start A5 5A and the mode is 0 or 1.
Descriptor decode_descriptor(std::span<const std::uint8_t, kDescriptorSize> bytes);

struct DeviceInfo {
  std::uint8_t model = 0;
  std::uint8_t firmware_major = 0, firmware_minor = 0;
  std::uint8_t hardware = 0;
  std::array<std::uint8_t, 16> serial{};
  std::string serial_hex() const;  // 32 upper-case hex digits, the order of the bytes
  friend bool operator==(const DeviceInfo&, const DeviceInfo&) = default;
};
// Payload: model, firmware minor, firmware major (a little-endian u16 major.minor), hardware,
// 16 serial bytes.
std::array<std::uint8_t, kInfoSize> encode_info(const DeviceInfo& info);
DeviceInfo decode_info(std::span<const std::uint8_t, kInfoSize> bytes);

enum class HealthStatus : std::uint8_t { Good = 0, Warning = 1, Error = 2 };
struct Health {
  HealthStatus status = HealthStatus::Good;
  std::uint16_t error_code = 0;
  friend bool operator==(const Health&, const Health&) = default;
};
const char* to_string(HealthStatus s);
// Payload: status, error code (u16). Throws on a status other than 0, 1, 2.
std::array<std::uint8_t, kHealthSize> encode_health(const Health& h);
Health decode_health(std::span<const std::uint8_t, kHealthSize> bytes);

struct Node {
  bool start = false;             // first node of a revolution
  std::uint8_t quality = 0;       // 0..63
  std::uint16_t angle_q6 = 0;     // 1/64 degree, clockwise, < 360 * 64
  std::uint16_t distance_q2 = 0;  // 1/4 mm; 0 = no return
  double angle_deg() const { return angle_q6 / 64.0; }
  double distance_m() const { return distance_q2 / 4000.0; }
  friend bool operator==(const Node&, const Node&) = default;
};
inline constexpr std::uint16_t kFullTurnQ6 = 360 * 64;

// Encodes a node; quality is cut to 6 bits, angle_q6 to 15 bits.
std::array<std::uint8_t, kNodeSize> encode_node(const Node& n);
// nullopt when the bytes are not a node: S == !S, C == 0, or an angle of 360 degrees or more.
std::optional<Node> decode_node(std::span<const std::uint8_t, kNodeSize> bytes);

// Streaming node decoder: feed it bytes as they come; it calls on_node(const Node&) for each
// valid node and drops one byte at a time on a broken one until the stream is aligned again.
// After a drop, a candidate node is believed only when the five bytes after it decode as a node
// too: one misaligned window passes the S/!S, C and angle checks about one time in five, two in
// a row about one in thirty, so resynchronisation seldom yields a bogus node (whose start flag
// could cut a revolution). Holds at most nine bytes between calls; allocates nothing.
class NodeParser {
 public:
  template <class OnNode>
  void feed(std::span<const std::uint8_t> bytes, OnNode&& on_node) {
    for (const std::uint8_t b : bytes) {
      pending_[count_++] = b;
      while (true) {
        const std::size_t need = resyncing_ ? 2 * kNodeSize : kNodeSize;
        if (count_ < need) break;
        const auto node =
            decode_node(std::span<const std::uint8_t, kNodeSize>(pending_.data(), kNodeSize));
        const bool confirmed =
            node && (!resyncing_ || decode_node(std::span<const std::uint8_t, kNodeSize>(
                                        pending_.data() + kNodeSize, kNodeSize)));
        if (confirmed) {
          ++nodes_;
          resyncing_ = false;
          shift(kNodeSize);
          on_node(*node);
        } else {
          ++dropped_bytes_;
          resyncing_ = true;
          shift(1);
        }
      }
    }
  }
  void reset() {
    count_ = 0;
    resyncing_ = false;
  }
  std::uint64_t nodes() const { return nodes_; }
  std::uint64_t dropped_bytes() const { return dropped_bytes_; }

 private:
  void shift(std::size_t n) {
    for (std::size_t i = n; i < count_; ++i) pending_[i - n] = pending_[i];
    count_ -= n;
  }
  std::array<std::uint8_t, 2 * kNodeSize> pending_{};
  std::size_t count_ = 0;
  bool resyncing_ = false;
  std::uint64_t nodes_ = 0, dropped_bytes_ = 0;
};

// The RPLIDAR angle (clockwise seen from above, degrees, 0 at the device's forward mark) as a
// bearing in the counter-clockwise LIDAR frame of docs/frames.md, radians in [-pi, pi).
float bearing_rad_of(std::uint16_t angle_q6);

}  // namespace floorcast::lidar

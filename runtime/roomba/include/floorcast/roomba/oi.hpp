#pragma once
// The iRobot Open Interface (OI) as pure functions, bytes <-> typed values: the commands the
// runtime sends, the sensor packets it reads, and the stream frames they arrive in. Source: the
// iRobot Roomba 500 Open Interface Specification and the iRobot Create 2 Open Interface (OI)
// Specification based on the Roomba 600 (2015/2018). Multi-byte values are big-endian; signed
// values are two's complement 16 bit.
#include <array>
#include <cstdint>
#include <functional>
#include <optional>
#include <span>
#include <vector>

#include "floorcast/core/error.hpp"

namespace floorcast::roomba {

namespace opcode {
inline constexpr std::uint8_t kStart = 128;
inline constexpr std::uint8_t kBaud = 129;
inline constexpr std::uint8_t kControl = 130;  // = Safe on the 500/600 series
inline constexpr std::uint8_t kSafe = 131;
inline constexpr std::uint8_t kFull = 132;
inline constexpr std::uint8_t kPower = 133;
inline constexpr std::uint8_t kSpot = 134;
inline constexpr std::uint8_t kClean = 135;
inline constexpr std::uint8_t kMax = 136;
inline constexpr std::uint8_t kDrive = 137;
inline constexpr std::uint8_t kMotors = 138;
inline constexpr std::uint8_t kLeds = 139;
inline constexpr std::uint8_t kSong = 140;
inline constexpr std::uint8_t kPlay = 141;
inline constexpr std::uint8_t kSensors = 142;
inline constexpr std::uint8_t kSeekDock = 143;
inline constexpr std::uint8_t kPwmMotors = 144;
inline constexpr std::uint8_t kDriveDirect = 145;
inline constexpr std::uint8_t kDrivePwm = 146;
inline constexpr std::uint8_t kStream = 148;
inline constexpr std::uint8_t kQueryList = 149;
inline constexpr std::uint8_t kPauseResumeStream = 150;
inline constexpr std::uint8_t kStop = 173;  // Create 2 / Roomba 600 firmware 3.x: OI off
}  // namespace opcode

// OI mode, packet 35.
enum class Mode : std::uint8_t { off = 0, passive = 1, safe = 2, full = 3 };
const char* to_string(Mode m);

// The model limits of Drive and Drive Direct (OI spec, opcodes 137 and 145).
inline constexpr int kMaxWheelSpeedMmps = 500;
inline constexpr int kMaxRadiusMm = 2000;
// Drive's special radii: 0x8000 or 0x7FFF drive straight; 1 turns in place counter-clockwise,
// -1 clockwise (then the velocity is each wheel's speed).
inline constexpr int kRadiusStraight = 32767;
inline constexpr int kRadiusStraightAlt = 32768;
inline constexpr int kRadiusTurnCcw = 1;
inline constexpr int kRadiusTurnCw = -1;

// ---- commands (each returns the exact bytes to send; arguments out of range throw core::Error)
// ----
std::vector<std::uint8_t> encode_start();
std::vector<std::uint8_t> encode_safe();
std::vector<std::uint8_t> encode_full();
std::vector<std::uint8_t> encode_stop();
// Drive 137: velocity -500..500 mm/s, radius -2000..2000 mm or one of the special radii.
std::vector<std::uint8_t> encode_drive(int velocity_mmps, int radius_mm);
// Drive Direct 145: right wheel first, then left; each -500..500 mm/s.
std::vector<std::uint8_t> encode_drive_direct(int right_mmps, int left_mmps);
// Sensors 142 (one packet id), Query List 149 and Stream 148 (1..n ids, each a known packet).
std::vector<std::uint8_t> encode_sensors(std::uint8_t packet_id);
std::vector<std::uint8_t> encode_query_list(std::span<const std::uint8_t> packet_ids);
std::vector<std::uint8_t> encode_stream(std::span<const std::uint8_t> packet_ids);
std::vector<std::uint8_t> encode_pause_resume_stream(bool resume);
// Song 140: song 0..4, 1..16 notes of (MIDI note 31..127, duration in 1/64 s); Play 141.
struct Note {
  std::uint8_t midi = 72;
  std::uint8_t duration_64ths = 16;
};
std::vector<std::uint8_t> encode_song(std::uint8_t song, std::span<const Note> notes);
std::vector<std::uint8_t> encode_play(std::uint8_t song);

// ---- sensor packets ----
// Data size in bytes of sensor packet `id` (7..58 and the groups 0..6, 100..107), or
// std::nullopt for an id the OI does not define.
std::optional<std::size_t> packet_size(std::uint8_t id);

// The packets the runtime needs, in the order the driver streams them (docs/hardware.md).
inline constexpr std::array<std::uint8_t, 15> kRuntimePackets{7,  9,  10, 11, 12, 13, 21, 22,
                                                              23, 25, 26, 35, 43, 44, 45};

// The decoded sensor values; `present` has bit `id` set for each packet id that was decoded.
struct Sensors {
  std::uint64_t present = 0;
  // 7: bumps and wheel drops
  bool bump_right = false, bump_left = false, wheel_drop_right = false, wheel_drop_left = false;
  std::array<bool, 4> cliff{};      // 9..12: left, front left, front right, right
  bool virtual_wall = false;        // 13
  std::uint8_t charging_state = 0;  // 21: 0 not charging .. 5 charging fault
  std::uint16_t voltage_mv = 0;     // 22
  std::int16_t current_ma = 0;      // 23, negative while discharging
  std::uint16_t charge_mah = 0;     // 25
  std::uint16_t capacity_mah = 0;   // 26
  Mode mode = Mode::off;            // 35
  std::uint16_t left_encoder = 0;   // 43, wraps 65535 -> 0
  std::uint16_t right_encoder = 0;  // 44
  std::uint8_t light_bumper = 0;    // 45, bits 0..5 left .. right

  bool has(std::uint8_t id) const { return id < 64 && ((present >> id) & 1u) != 0; }
};

// Decodes one packet's data bytes (exactly packet_size(id) of them) into `out`. Packets the
// runtime does not use are accepted and ignored. Throws core::Error on an unknown id or a wrong
// size.
void decode_packet(std::uint8_t id, std::span<const std::uint8_t> data, Sensors& out);
// Encodes `s`'s value of packet `id` (the simulator's side); unused packets encode as zeros.
void encode_packet(std::uint8_t id, const Sensors& s, std::vector<std::uint8_t>& out);

// A Query List answer: the packets' data concatenated in the order asked, no header.
std::size_t query_response_size(std::span<const std::uint8_t> packet_ids);
Sensors decode_query_response(std::span<const std::uint8_t> packet_ids,
                              std::span<const std::uint8_t> bytes);

// ---- stream frames (Stream 148): [19][n][id, data]...[checksum] ----
// n counts the bytes between itself and the checksum; all bytes of the frame, header and
// checksum included, sum to 0 mod 256.
inline constexpr std::uint8_t kStreamHeader = 19;
std::vector<std::uint8_t> encode_stream_frame(std::span<const std::uint8_t> packet_ids,
                                              const Sensors& s);

// Incremental stream-frame parser. It accepts a frame only if the checksum holds and the
// payload is a whole sequence of known packet ids with their exact sizes. On a bad frame it
// resynchronises by searching for the next header from the byte after the rejected one, within
// the bytes it already holds, so a torn frame (cut short, the next frame following) costs only
// itself: the next frame's bytes are never discarded with it. Allocation-free after the first
// frames (the pending buffer keeps its capacity).
class StreamParser {
 public:
  struct Stats {
    std::uint64_t frames = 0;
    std::uint64_t bad_checksum = 0;
    std::uint64_t bad_payload = 0;    // checksum right, ids or sizes wrong
    std::uint64_t bad_length = 0;     // n is not the expected payload length
    std::uint64_t skipped_bytes = 0;  // bytes outside any accepted frame
  };

  // Calls on_frame(const Sensors&) once per accepted frame, in order.
  template <class OnFrame>
  void feed(std::span<const std::uint8_t> bytes, OnFrame&& on_frame) {
    pending_.insert(pending_.end(), bytes.begin(), bytes.end());
    std::size_t pos = 0;
    const std::size_t end = pending_.size();
    for (;;) {
      std::size_t h = pos;
      while (h < end && pending_[h] != kStreamHeader) ++h;
      stats_.skipped_bytes += h - pos;
      pos = h;
      if (end - pos < 2) break;
      const std::size_t total = std::size_t(pending_[pos + 1]) + 3;
      if (expected_ != 0 && pending_[pos + 1] != expected_) {
        ++stats_.bad_length;
        ++stats_.skipped_bytes;
        ++pos;
        continue;
      }
      if (end - pos < total) break;  // wait for the rest of the frame
      if (accept(std::span(pending_).subspan(pos, total))) {
        on_frame(static_cast<const Sensors&>(frame_));
        pos += total;
      } else {
        ++stats_.skipped_bytes;  // the rejected header; search again right after it
        ++pos;
      }
    }
    pending_.erase(pending_.begin(), pending_.begin() + std::ptrdiff_t(pos));
  }
  // The payload length n of the frames the stream was asked for (Stream 148 fixes it), or 0 for
  // any. With it, a stray 19 in garbage or in a torn frame's data is rejected at once; without
  // it a stray header with a large n holds up to 258 bytes before the checksum refutes it.
  void expect_payload_length(std::uint8_t n) { expected_ = n; }
  const Stats& stats() const { return stats_; }
  void reset() {
    pending_.clear();
    stats_ = {};
  }

 private:
  // Checks one candidate frame (header .. checksum) and decodes it into frame_.
  bool accept(std::span<const std::uint8_t> frame);

  std::uint8_t expected_ = 0;
  std::vector<std::uint8_t> pending_;  // bytes not yet part of an accepted or rejected frame
  Sensors frame_;
  Stats stats_;
};

// ---- the command side, decoded (the simulator's and the tests' view of what was sent) ----
struct Command {
  std::uint8_t opcode = 0;
  std::vector<std::uint8_t> data;  // the bytes after the opcode
  // Drive 137: velocity, radius (0x8000 decodes as 32768); Drive Direct 145: right, left.
  int velocity_mmps() const;
  int radius_mm() const;
  int right_mmps() const;
  int left_mmps() const;
  // A Drive with velocity 0, a Drive Direct with both wheels 0, or Stop 173.
  bool stops_motors() const;
};

// Splits a byte stream into commands by their opcodes' lengths (variable for Song, Stream,
// Query List). Bytes that are no opcode are skipped, as the Roomba does.
class CommandDecoder {
 public:
  void feed(std::span<const std::uint8_t> bytes,
            const std::function<void(const Command&)>& on_command);
  std::uint64_t skipped_bytes() const { return skipped_; }

 private:
  std::vector<std::uint8_t> buf_;
  std::uint64_t skipped_ = 0;
};

}  // namespace floorcast::roomba

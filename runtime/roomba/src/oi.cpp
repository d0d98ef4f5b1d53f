#include "floorcast/roomba/oi.hpp"

#include <numeric>

namespace floorcast::roomba {
namespace {

void put16(std::vector<std::uint8_t>& out, int v) {
  const auto u = std::uint16_t(v & 0xFFFF);
  out.push_back(std::uint8_t(u >> 8));
  out.push_back(std::uint8_t(u & 0xFF));
}
std::uint16_t get_u16(const std::uint8_t* p) { return std::uint16_t((p[0] << 8) | p[1]); }
std::int16_t get_s16(const std::uint8_t* p) { return std::int16_t(get_u16(p)); }

void check_speed(int v, const char* what) {
  if (v < -kMaxWheelSpeedMmps || v > kMaxWheelSpeedMmps)
    core::fail("OI: ", what, " ", v, " mm/s outside -500..500");
}

std::vector<std::uint8_t> with_ids(std::uint8_t op, std::span<const std::uint8_t> ids) {
  if (ids.empty() || ids.size() > 255)
    core::fail("OI: ", int(op), " needs 1..255 packet ids, got ", ids.size());
  std::vector<std::uint8_t> out{op, std::uint8_t(ids.size())};
  for (const std::uint8_t id : ids) {
    if (!packet_size(id)) core::fail("OI: packet id ", int(id), " is not defined");
    out.push_back(id);
  }
  return out;
}

// The packets a group id stands for (OI spec, "Group Packet ID"), as a first..last range.
std::optional<std::pair<std::uint8_t, std::uint8_t>> group_range(std::uint8_t id) {
  switch (id) {
    case 0:
      return std::pair<std::uint8_t, std::uint8_t>{7, 26};
    case 1:
      return std::pair<std::uint8_t, std::uint8_t>{7, 16};
    case 2:
      return std::pair<std::uint8_t, std::uint8_t>{17, 20};
    case 3:
      return std::pair<std::uint8_t, std::uint8_t>{21, 26};
    case 4:
      return std::pair<std::uint8_t, std::uint8_t>{27, 34};
    case 5:
      return std::pair<std::uint8_t, std::uint8_t>{35, 42};
    case 6:
      return std::pair<std::uint8_t, std::uint8_t>{7, 42};
    case 100:
      return std::pair<std::uint8_t, std::uint8_t>{7, 58};
    case 101:
      return std::pair<std::uint8_t, std::uint8_t>{43, 58};
    case 106:
      return std::pair<std::uint8_t, std::uint8_t>{46, 51};
    case 107:
      return std::pair<std::uint8_t, std::uint8_t>{54, 58};
    default:
      return std::nullopt;
  }
}

// Data sizes of the single packets 7..58 (OI spec, "Sensor Packets").
constexpr std::array<std::uint8_t, 59> kSize = {0, 0, 0, 0, 0, 0, 0,  // 0..6 are groups
                                                1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1,  // 7..18
                                                2, 2, 1, 2, 2, 1, 2, 2,              // 19..26
                                                2, 2, 2, 2, 2, 1, 2, 1,              // 27..34
                                                1, 1, 1, 1, 2, 2, 2, 2,              // 35..42
                                                2, 2, 1, 2, 2, 2, 2, 2, 2, 1, 1, 2,
                                                2, 2, 2, 1};  // 43..58

}  // namespace

const char* to_string(Mode m) {
  switch (m) {
    case Mode::off:
      return "off";
    case Mode::passive:
      return "passive";
    case Mode::safe:
      return "safe";
    case Mode::full:
      return "full";
  }
  return "unknown";
}

std::vector<std::uint8_t> encode_start() { return {opcode::kStart}; }
std::vector<std::uint8_t> encode_safe() { return {opcode::kSafe}; }
std::vector<std::uint8_t> encode_full() { return {opcode::kFull}; }
std::vector<std::uint8_t> encode_stop() { return {opcode::kStop}; }

std::vector<std::uint8_t> encode_drive(int velocity_mmps, int radius_mm) {
  check_speed(velocity_mmps, "Drive velocity");
  const bool special = radius_mm == kRadiusStraight || radius_mm == kRadiusStraightAlt;
  if (!special && (radius_mm < -kMaxRadiusMm || radius_mm > kMaxRadiusMm))
    core::fail("OI: Drive radius ", radius_mm, " mm outside -2000..2000 (or 32767/32768 straight)");
  std::vector<std::uint8_t> out{opcode::kDrive};
  put16(out, velocity_mmps);
  put16(out, radius_mm);
  return out;
}

std::vector<std::uint8_t> encode_drive_direct(int right_mmps, int left_mmps) {
  check_speed(right_mmps, "Drive Direct right wheel");
  check_speed(left_mmps, "Drive Direct left wheel");
  std::vector<std::uint8_t> out{opcode::kDriveDirect};
  put16(out, right_mmps);
  put16(out, left_mmps);
  return out;
}

std::vector<std::uint8_t> encode_sensors(std::uint8_t packet_id) {
  if (!packet_size(packet_id)) core::fail("OI: packet id ", int(packet_id), " is not defined");
  return {opcode::kSensors, packet_id};
}
std::vector<std::uint8_t> encode_query_list(std::span<const std::uint8_t> ids) {
  return with_ids(opcode::kQueryList, ids);
}
std::vector<std::uint8_t> encode_stream(std::span<const std::uint8_t> ids) {
  return with_ids(opcode::kStream, ids);
}
std::vector<std::uint8_t> encode_pause_resume_stream(bool resume) {
  return {opcode::kPauseResumeStream, std::uint8_t(resume ? 1 : 0)};
}

std::vector<std::uint8_t> encode_song(std::uint8_t song, std::span<const Note> notes) {
  if (song > 4) core::fail("OI: song number ", int(song), " outside 0..4");
  if (notes.empty() || notes.size() > 16)
    core::fail("OI: a song has 1..16 notes, got ", notes.size());
  std::vector<std::uint8_t> out{opcode::kSong, song, std::uint8_t(notes.size())};
  for (const Note& n : notes) {
    if (n.midi < 31 || n.midi > 127) core::fail("OI: note ", int(n.midi), " outside MIDI 31..127");
    out.push_back(n.midi);
    out.push_back(n.duration_64ths);
  }
  return out;
}
std::vector<std::uint8_t> encode_play(std::uint8_t song) {
  if (song > 4) core::fail("OI: song number ", int(song), " outside 0..4");
  return {opcode::kPlay, song};
}

std::optional<std::size_t> packet_size(std::uint8_t id) {
  if (const auto g = group_range(id)) {
    std::size_t n = 0;
    for (int i = g->first; i <= g->second; ++i) n += kSize[std::size_t(i)];
    return n;
  }
  if (id >= 7 && id <= 58) return kSize[id];
  return std::nullopt;
}

void decode_packet(std::uint8_t id, std::span<const std::uint8_t> data, Sensors& out) {
  const auto size = packet_size(id);
  if (!size) core::fail("OI: packet id ", int(id), " is not defined");
  if (data.size() != *size)
    core::fail("OI: packet ", int(id), " has ", *size, " data bytes, got ", data.size());
  if (const auto g = group_range(id)) {
    std::size_t at = 0;
    for (int i = g->first; i <= g->second; ++i) {
      const std::size_t n = kSize[std::size_t(i)];
      decode_packet(std::uint8_t(i), data.subspan(at, n), out);
      at += n;
    }
    return;
  }
  const std::uint8_t* p = data.data();
  switch (id) {
    case 7:
      out.bump_right = p[0] & 0x01;
      out.bump_left = p[0] & 0x02;
      out.wheel_drop_right = p[0] & 0x04;
      out.wheel_drop_left = p[0] & 0x08;
      break;
    case 9:
    case 10:
    case 11:
    case 12:
      out.cliff[std::size_t(id - 9)] = p[0] & 0x01;
      break;
    case 13:
      out.virtual_wall = p[0] & 0x01;
      break;
    case 21:
      out.charging_state = p[0];
      break;
    case 22:
      out.voltage_mv = get_u16(p);
      break;
    case 23:
      out.current_ma = get_s16(p);
      break;
    case 25:
      out.charge_mah = get_u16(p);
      break;
    case 26:
      out.capacity_mah = get_u16(p);
      break;
    case 35:
      if (p[0] > 3) core::fail("OI: packet 35 (OI mode) value ", int(p[0]), " outside 0..3");
      out.mode = Mode(p[0]);
      break;
    case 43:
      out.left_encoder = get_u16(p);
      break;
    case 44:
      out.right_encoder = get_u16(p);
      break;
    case 45:
      out.light_bumper = p[0] & 0x3F;
      break;
    default:
      break;  // defined, but the runtime does not use it
  }
  out.present |= std::uint64_t(1) << id;
}

void encode_packet(std::uint8_t id, const Sensors& s, std::vector<std::uint8_t>& out) {
  const auto size = packet_size(id);
  if (!size) core::fail("OI: packet id ", int(id), " is not defined");
  if (const auto g = group_range(id)) {
    for (int i = g->first; i <= g->second; ++i) encode_packet(std::uint8_t(i), s, out);
    return;
  }
  switch (id) {
    case 7:
      out.push_back(std::uint8_t((s.bump_right ? 1 : 0) | (s.bump_left ? 2 : 0) |
                                 (s.wheel_drop_right ? 4 : 0) | (s.wheel_drop_left ? 8 : 0)));
      break;
    case 9:
    case 10:
    case 11:
    case 12:
      out.push_back(s.cliff[std::size_t(id - 9)] ? 1 : 0);
      break;
    case 13:
      out.push_back(s.virtual_wall ? 1 : 0);
      break;
    case 21:
      out.push_back(s.charging_state);
      break;
    case 22:
      put16(out, s.voltage_mv);
      break;
    case 23:
      put16(out, s.current_ma);
      break;
    case 25:
      put16(out, s.charge_mah);
      break;
    case 26:
      put16(out, s.capacity_mah);
      break;
    case 35:
      out.push_back(std::uint8_t(s.mode));
      break;
    case 43:
      put16(out, s.left_encoder);
      break;
    case 44:
      put16(out, s.right_encoder);
      break;
    case 45:
      out.push_back(s.light_bumper & 0x3F);
      break;
    default:
      out.insert(out.end(), *size, 0);
      break;
  }
}

std::size_t query_response_size(std::span<const std::uint8_t> ids) {
  std::size_t n = 0;
  for (const std::uint8_t id : ids) {
    const auto size = packet_size(id);
    if (!size) core::fail("OI: packet id ", int(id), " is not defined");
    n += *size;
  }
  return n;
}

Sensors decode_query_response(std::span<const std::uint8_t> ids,
                              std::span<const std::uint8_t> bytes) {
  if (bytes.size() != query_response_size(ids))
    core::fail("OI: Query List answer has ", bytes.size(), " bytes, expected ",
               query_response_size(ids));
  Sensors s;
  std::size_t at = 0;
  for (const std::uint8_t id : ids) {
    const std::size_t n = *packet_size(id);
    decode_packet(id, bytes.subspan(at, n), s);
    at += n;
  }
  return s;
}

std::vector<std::uint8_t> encode_stream_frame(std::span<const std::uint8_t> ids, const Sensors& s) {
  std::vector<std::uint8_t> out{kStreamHeader, 0};
  for (const std::uint8_t id : ids) {
    out.push_back(id);
    encode_packet(id, s, out);
  }
  if (out.size() - 2 > 255) core::fail("OI: stream frame payload ", out.size() - 2, " bytes > 255");
  out[1] = std::uint8_t(out.size() - 2);
  const unsigned sum = std::accumulate(out.begin(), out.end(), 0u);
  out.push_back(std::uint8_t((256 - (sum & 0xFF)) & 0xFF));
  return out;
}

bool StreamParser::accept(std::span<const std::uint8_t> frame) {
  unsigned sum = 0;
  for (const std::uint8_t b : frame) sum += b;
  if ((sum & 0xFF) != 0) {
    ++stats_.bad_checksum;
    return false;
  }
  // Walk the payload: [id][data]... must end exactly at the checksum.
  const std::size_t end = frame.size() - 1;
  std::size_t at = 2;
  while (at < end) {
    const auto size = packet_size(frame[at]);
    if (!size || at + 1 + *size > end) {
      ++stats_.bad_payload;
      return false;
    }
    at += 1 + *size;
  }
  if (frame.size() == 3) {  // n = 0: no packet at all is no frame the OI sends
    ++stats_.bad_payload;
    return false;
  }
  Sensors s;
  try {
    for (at = 2; at < end;) {
      const std::uint8_t id = frame[at];
      const std::size_t size = *packet_size(id);
      decode_packet(id, frame.subspan(at + 1, size), s);
      at += 1 + size;
    }
  } catch (const core::Error&) {  // a value out of its range (OI mode > 3)
    ++stats_.bad_payload;
    return false;
  }
  frame_ = s;
  ++stats_.frames;
  return true;
}

int Command::velocity_mmps() const { return data.size() >= 2 ? get_s16(&data[0]) : 0; }
int Command::radius_mm() const {
  if (data.size() < 4) return 0;
  const std::uint16_t u = get_u16(&data[2]);
  return u == 0x8000 ? kRadiusStraightAlt : get_s16(&data[2]);
}
int Command::right_mmps() const { return data.size() >= 2 ? get_s16(&data[0]) : 0; }
int Command::left_mmps() const { return data.size() >= 4 ? get_s16(&data[2]) : 0; }
bool Command::stops_motors() const {
  if (opcode == opcode::kStop) return true;
  if (opcode == opcode::kDrive) return velocity_mmps() == 0;
  if (opcode == opcode::kDriveDirect) return right_mmps() == 0 && left_mmps() == 0;
  return false;
}

namespace {
// Data bytes after the opcode, or -1 when it depends on the next bytes, or -2: no opcode.
int fixed_length(std::uint8_t op) {
  switch (op) {
    case 128:
    case 130:
    case 131:
    case 132:
    case 133:
    case 134:
    case 135:
    case 136:
    case 143:
    case 173:
      return 0;
    case 129:
    case 138:
    case 141:
    case 142:
    case 147:
    case 150:
    case 165:
      return 1;
    case 162:
      return 2;
    case 139:
    case 144:
    case 168:
      return 3;
    case 137:
    case 145:
    case 146:
    case 163:
    case 164:
      return 4;
    case 167:
      return 15;
    case 140:
    case 148:
    case 149:
      return -1;
    default:
      return -2;
  }
}
}  // namespace

void CommandDecoder::feed(std::span<const std::uint8_t> bytes,
                          const std::function<void(const Command&)>& on_command) {
  buf_.insert(buf_.end(), bytes.begin(), bytes.end());
  std::size_t pos = 0;
  while (pos < buf_.size()) {
    const std::uint8_t op = buf_[pos];
    int len = fixed_length(op);
    if (len == -2) {
      ++skipped_;
      ++pos;
      continue;
    }
    const std::size_t avail = buf_.size() - pos - 1;
    if (len == -1) {
      if (op == opcode::kSong) {
        if (avail < 2) break;
        len = 2 + 2 * buf_[pos + 2];
      } else {
        if (avail < 1) break;
        len = 1 + buf_[pos + 1];
      }
    }
    if (avail < std::size_t(len)) break;
    Command c{op,
              std::vector<std::uint8_t>(buf_.begin() + std::ptrdiff_t(pos + 1),
                                        buf_.begin() + std::ptrdiff_t(pos + 1 + std::size_t(len)))};
    pos += 1 + std::size_t(len);
    on_command(c);
  }
  buf_.erase(buf_.begin(), buf_.begin() + std::ptrdiff_t(pos));
}

}  // namespace floorcast::roomba

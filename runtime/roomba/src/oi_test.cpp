// Byte-exact fixtures from the iRobot Create 2 Open Interface (OI) Specification based on the
// Roomba 600 (the examples it gives are marked "spec example").
// g++ 12 at -O3 reports copies of small std::vector<uint8_t> fixtures as overflowing a region of
// size 0 (a known false positive of -Wstringop-overflow, GCC bug 106199); the fixtures are fine.
#pragma GCC diagnostic ignored "-Wstringop-overflow"
#include "floorcast/roomba/oi.hpp"

#include <gtest/gtest.h>

#include "floorcast/roomba/odometry.hpp"

namespace floorcast::roomba {
namespace {

using Bytes = std::vector<std::uint8_t>;

TEST(OiCommands, ModesAndStop) {
  EXPECT_EQ(encode_start(), Bytes{128});
  EXPECT_EQ(encode_safe(), Bytes{131});
  EXPECT_EQ(encode_full(), Bytes{132});
  EXPECT_EQ(encode_stop(), Bytes{173});
}

TEST(OiCommands, DriveSpecExampleReverseWithRadius) {
  // spec example: reverse at -200 mm/s turning on a 500 mm radius.
  EXPECT_EQ(encode_drive(-200, 500), (Bytes{137, 255, 56, 1, 244}));
}

TEST(OiCommands, DriveSpecialRadiiAndNegativeRadius) {
  EXPECT_EQ(encode_drive(100, kRadiusStraight), (Bytes{137, 0x00, 0x64, 0x7F, 0xFF}));
  EXPECT_EQ(encode_drive(100, kRadiusStraightAlt), (Bytes{137, 0x00, 0x64, 0x80, 0x00}));
  EXPECT_EQ(encode_drive(300, kRadiusTurnCw), (Bytes{137, 0x01, 0x2C, 0xFF, 0xFF}));
  EXPECT_EQ(encode_drive(300, kRadiusTurnCcw), (Bytes{137, 0x01, 0x2C, 0x00, 0x01}));
  EXPECT_EQ(encode_drive(-500, -2000), (Bytes{137, 0xFE, 0x0C, 0xF8, 0x30}));
  EXPECT_EQ(encode_drive(0, 0), (Bytes{137, 0, 0, 0, 0}));
  EXPECT_THROW(encode_drive(501, 0), core::Error);
  EXPECT_THROW(encode_drive(-501, 0), core::Error);
  EXPECT_THROW(encode_drive(100, 2001), core::Error);
  EXPECT_THROW(encode_drive(100, -2001), core::Error);
}

TEST(OiCommands, DriveDirectIsRightWheelFirst) {
  EXPECT_EQ(encode_drive_direct(500, -500), (Bytes{145, 0x01, 0xF4, 0xFE, 0x0C}));
  EXPECT_EQ(encode_drive_direct(-1, 1), (Bytes{145, 0xFF, 0xFF, 0x00, 0x01}));
  EXPECT_THROW(encode_drive_direct(0, 501), core::Error);
}

TEST(OiCommands, SensorsQueryStreamPause) {
  EXPECT_EQ(encode_sensors(7), (Bytes{142, 7}));
  const std::array<std::uint8_t, 2> ids{29, 13};  // spec example
  EXPECT_EQ(encode_query_list(ids), (Bytes{149, 2, 29, 13}));
  EXPECT_EQ(encode_stream(ids), (Bytes{148, 2, 29, 13}));
  EXPECT_EQ(encode_pause_resume_stream(false), (Bytes{150, 0}));
  EXPECT_EQ(encode_pause_resume_stream(true), (Bytes{150, 1}));
  const std::array<std::uint8_t, 1> bad{59};
  EXPECT_THROW(encode_stream(bad), core::Error);
  EXPECT_THROW(encode_sensors(200), core::Error);
}

TEST(OiCommands, SongSpecExampleAndPlay) {
  // spec example: song 0, four notes.
  const std::array<Note, 4> notes{Note{62, 12}, Note{66, 12}, Note{69, 12}, Note{74, 36}};
  EXPECT_EQ(encode_song(0, notes), (Bytes{140, 0, 4, 62, 12, 66, 12, 69, 12, 74, 36}));
  EXPECT_EQ(encode_play(0), (Bytes{141, 0}));
  EXPECT_THROW(encode_play(5), core::Error);
  const std::array<Note, 1> low{Note{30, 8}};
  EXPECT_THROW(encode_song(0, low), core::Error);
}

TEST(OiPackets, SizesPerSpec) {
  EXPECT_EQ(packet_size(7), 1u);
  EXPECT_EQ(packet_size(22), 2u);
  EXPECT_EQ(packet_size(35), 1u);
  EXPECT_EQ(packet_size(43), 2u);
  EXPECT_EQ(packet_size(45), 1u);
  EXPECT_EQ(packet_size(0), 26u);
  EXPECT_EQ(packet_size(6), 52u);
  EXPECT_EQ(packet_size(100), 80u);
  EXPECT_EQ(packet_size(101), 28u);
  EXPECT_EQ(packet_size(107), 9u);
  EXPECT_FALSE(packet_size(59));
  EXPECT_FALSE(packet_size(108));
  EXPECT_EQ(query_response_size(kRuntimePackets), 21u);
}

TEST(OiPackets, DecodeBitsAndSignedValues) {
  Sensors s;
  decode_packet(7, Bytes{0x0B}, s);  // bump right, bump left, wheel drop left
  EXPECT_TRUE(s.bump_right && s.bump_left && s.wheel_drop_left);
  EXPECT_FALSE(s.wheel_drop_right);
  decode_packet(23, Bytes{0xFE, 0x0C}, s);
  EXPECT_EQ(s.current_ma, -500);
  decode_packet(22, Bytes{0x3E, 0x80}, s);
  EXPECT_EQ(s.voltage_mv, 16000);
  decode_packet(43, Bytes{0xFF, 0xFE}, s);
  EXPECT_EQ(s.left_encoder, 65534);
  decode_packet(35, Bytes{2}, s);
  EXPECT_EQ(s.mode, Mode::safe);
  EXPECT_TRUE(s.has(7) && s.has(23) && s.has(35) && !s.has(44));
  EXPECT_THROW(decode_packet(35, Bytes{4}, s), core::Error);
  EXPECT_THROW(decode_packet(22, Bytes{1}, s), core::Error);
}

TEST(OiStream, SpecExampleFrame) {
  // spec example: the answer to [148][2][29][13] is 19 5 29 2 25 13 0 163.
  const Bytes frame{19, 5, 29, 2, 25, 13, 0, 163};
  StreamParser p;
  int n = 0;
  p.feed(frame, [&](const Sensors& s) {
    ++n;
    EXPECT_TRUE(s.has(29) && s.has(13));
    EXPECT_FALSE(s.virtual_wall);
  });
  EXPECT_EQ(n, 1);
  const std::array<std::uint8_t, 2> ids{29, 13};
  Sensors s;
  s.virtual_wall = true;
  EXPECT_EQ(encode_stream_frame(ids, s), (Bytes{19, 5, 29, 0, 0, 13, 1, 0xBD}));
}

Sensors sample() {
  Sensors s;
  s.bump_left = true;
  s.cliff = {false, true, false, false};
  s.charging_state = 2;
  s.voltage_mv = 15321;
  s.current_ma = -1234;
  s.charge_mah = 2100;
  s.capacity_mah = 2696;
  s.mode = Mode::safe;
  s.left_encoder = 65535;
  s.right_encoder = 1;
  s.light_bumper = 0x21;
  return s;
}

TEST(OiStream, RoundTripOfTheRuntimePackets) {
  const Bytes frame = encode_stream_frame(kRuntimePackets, sample());
  EXPECT_EQ(frame.size(), 2 + 15 + 21 + 1u);
  unsigned sum = 0;
  for (auto b : frame) sum += b;
  EXPECT_EQ(sum % 256, 0u);
  StreamParser p;
  std::vector<Sensors> got;
  p.feed(frame, [&](const Sensors& s) { got.push_back(s); });
  ASSERT_EQ(got.size(), 1u);
  const Sensors& s = got[0];
  EXPECT_TRUE(s.bump_left && !s.bump_right && s.cliff[1] && !s.cliff[0]);
  EXPECT_EQ(s.voltage_mv, 15321);
  EXPECT_EQ(s.current_ma, -1234);
  EXPECT_EQ(s.charge_mah, 2100);
  EXPECT_EQ(s.capacity_mah, 2696);
  EXPECT_EQ(s.mode, Mode::safe);
  EXPECT_EQ(s.left_encoder, 65535);
  EXPECT_EQ(s.right_encoder, 1);
  EXPECT_EQ(s.light_bumper, 0x21);
  for (auto id : kRuntimePackets) EXPECT_TRUE(s.has(id)) << int(id);
}

TEST(OiStream, ByteByByteAndGarbageBetweenFrames) {
  const Bytes frame = encode_stream_frame(kRuntimePackets, sample());
  Bytes stream{0x00, 0x13, 0xFF, 19, 7};  // garbage, including stray headers
  for (int i = 0; i < 3; ++i) {
    stream.insert(stream.end(), frame.begin(), frame.end());
    stream.push_back(0xAA);
  }
  StreamParser p;
  p.expect_payload_length(frame[1]);
  int n = 0;
  for (const auto b : stream) p.feed(std::span(&b, 1), [&](const Sensors&) { ++n; });
  EXPECT_EQ(n, 3);
  EXPECT_EQ(p.stats().frames, 3u);
  // Without the expected length the stray header with n = 255 holds 258 bytes before its
  // checksum refutes it; then every frame in them is still found.
  StreamParser q;
  n = 0;
  q.feed(stream, [&](const Sensors&) { ++n; });
  EXPECT_EQ(n, 0);
  const Bytes more(300, 0);
  q.feed(more, [&](const Sensors&) { ++n; });
  EXPECT_EQ(n, 3);
}

TEST(OiStream, BadChecksumLosesOnlyThatFrame) {
  const Bytes frame = encode_stream_frame(kRuntimePackets, sample());
  Bytes bad = frame;
  bad.back() ^= 0x5A;
  Bytes stream = frame;
  stream.insert(stream.end(), bad.begin(), bad.end());
  stream.insert(stream.end(), frame.begin(), frame.end());
  StreamParser p;
  int n = 0;
  p.feed(stream, [&](const Sensors&) { ++n; });
  EXPECT_EQ(n, 2);
  EXPECT_EQ(p.stats().bad_checksum, 1u);
}

TEST(OiStream, TornFrameLosesOnlyItself) {
  const Bytes frame = encode_stream_frame(kRuntimePackets, sample());
  for (std::size_t cut = 1; cut < frame.size(); ++cut) {
    Bytes stream(frame.begin(), frame.begin() + long(cut));  // torn: the rest never came
    stream.insert(stream.end(), frame.begin(), frame.end());
    stream.insert(stream.end(), frame.begin(), frame.end());
    for (const bool expect : {false, true}) {
      StreamParser p;
      if (expect) p.expect_payload_length(frame[1]);
      int n = 0;
      p.feed(stream, [&](const Sensors&) { ++n; });
      EXPECT_EQ(n, 2) << "cut after " << cut << " bytes, expected length " << expect;
    }
  }
}

TEST(OiStream, ChecksumRightButPayloadWrongIsRejected) {
  // [19][3][59 (no such packet)][0][0] with a matching checksum.
  Bytes f{19, 3, 59, 0, 0};
  unsigned sum = 0;
  for (auto b : f) sum += b;
  f.push_back(std::uint8_t(256 - sum % 256));
  StreamParser p;
  int n = 0;
  p.feed(f, [&](const Sensors&) { ++n; });
  EXPECT_EQ(n, 0);
  EXPECT_EQ(p.stats().bad_payload, 1u);
}

TEST(OiCommandDecoder, SplitsByLengthsAndSkipsNonOpcodes) {
  Bytes in{0x00, 128, 131};
  for (auto b : encode_drive(-200, 500)) in.push_back(b);
  const std::array<Note, 2> notes{Note{60, 8}, Note{64, 8}};
  for (auto b : encode_song(1, notes)) in.push_back(b);
  for (auto b : encode_stream(kRuntimePackets)) in.push_back(b);
  for (auto b : encode_drive_direct(0, 0)) in.push_back(b);
  CommandDecoder d;
  std::vector<Command> got;
  // Split in two at an awkward place: in the middle of the song.
  const std::size_t half = 10;
  d.feed(std::span(in).first(half), [&](const Command& c) { got.push_back(c); });
  d.feed(std::span(in).subspan(half), [&](const Command& c) { got.push_back(c); });
  ASSERT_EQ(got.size(), 6u);
  EXPECT_EQ(d.skipped_bytes(), 1u);
  EXPECT_EQ(got[2].opcode, opcode::kDrive);
  EXPECT_EQ(got[2].velocity_mmps(), -200);
  EXPECT_EQ(got[2].radius_mm(), 500);
  EXPECT_EQ(got[3].data.size(), 6u);
  EXPECT_EQ(got[4].data.size(), 16u);
  EXPECT_TRUE(got[5].stops_motors());
  EXPECT_FALSE(got[2].stops_motors());
}

TEST(Odometry, EncoderDeltaWrapsBothWays) {
  EXPECT_EQ(encoder_delta(65530, 4), 10);
  EXPECT_EQ(encoder_delta(4, 65530), -10);
  EXPECT_EQ(encoder_delta(100, 100), 0);
}

TEST(Odometry, StraightTurnAndWrap) {
  WheelOdometry o;
  const double m = o.geometry().metres_per_count();
  EXPECT_NEAR(m, 3.14159265 * 0.072 / 508.8, 1e-9);
  o.update(65000, 65000, core::TimePoint{});
  // 1000 counts forward on both wheels, crossing 65535 -> 0.
  auto p = o.update(std::uint16_t(65000 + 1000), std::uint16_t(65000 + 1000), core::time_at(1.0));
  EXPECT_NEAR(p.pose.x, 1000 * m, 1e-9);
  EXPECT_NEAR(p.pose.y, 0, 1e-12);
  EXPECT_EQ(p.stamp, core::time_at(1.0));
  // Turn in place counter-clockwise: left back, right forward by k counts: dtheta = 2 k m / b.
  WheelOdometry t;
  t.update(0, 0, core::TimePoint{});
  const auto q = t.update(std::uint16_t(-100), 100, core::time_at(0.1));
  EXPECT_NEAR(q.pose.theta, 2 * 100 * m / 0.235, 1e-9);
  EXPECT_NEAR(q.pose.x, 0, 1e-12);
  // Reverse with wrap below 0.
  WheelOdometry r;
  r.update(5, 5, core::TimePoint{});
  EXPECT_NEAR(r.update(65535 - 4, 65535 - 4, core::time_at(0.1)).pose.x, -10 * m, 1e-9);
}

// A reconnect: the Roomba drove on during the 2 s gap and its counts went on, so the gap's
// motion is kept; counts that moved more than the wheels could (a power cycle reset them) only
// set the new reference.
TEST(Odometry, AReconnectKeepsTheGapsMotionWhenTheWheelsCouldHaveMadeIt) {
  WheelOdometry o;
  const double m = o.geometry().metres_per_count();
  o.update(100, 100, core::time_at(0.0));
  o.update(200, 200, core::time_at(0.1));
  o.rebase();
  // 2 s at 0.35 m/s: 0.7 m = 1583 counts, within 0.5 m/s x 2 s.
  auto p = o.update(200 + 1583, 200 + 1583, core::time_at(2.1));
  EXPECT_NEAR(p.pose.x, (100 + 1583) * m, 1e-9);
  p = o.update(200 + 1593, 200 + 1593, core::time_at(2.115));
  EXPECT_NEAR(p.pose.x, (100 + 1593) * m, 1e-9);
  // Power-cycled: the counts restart near 0 (a jump of -1793 counts after 0.2 s: 0.8 m > 0.1 m).
  o.rebase();
  p = o.update(3, 3, core::time_at(2.315));
  EXPECT_NEAR(p.pose.x, (100 + 1593) * m, 1e-9);
  p = o.update(13, 13, core::time_at(2.33));
  EXPECT_NEAR(p.pose.x, (100 + 1603) * m, 1e-9);
  // A gap too long for the counts to be unambiguous: rebased.
  o.rebase();
  p = o.update(113, 113, core::time_at(60.0));
  EXPECT_NEAR(p.pose.x, (100 + 1603) * m, 1e-9);
}

TEST(Odometry, QuarterCircleEndsWhereTheArcDoes) {
  // Left wheel on radius R - b/2, right on R + b/2, a quarter turn in 15 ms steps.
  WheelOdometry o;
  const double m = o.geometry().metres_per_count(), b = 0.235, R = 1.0;
  const double total_l = (R - b / 2) * 3.14159265358979 / 2 / m;
  const double total_r = (R + b / 2) * 3.14159265358979 / 2 / m;
  o.update(0, 0, core::TimePoint{});
  const int steps = 400;
  OdometryPose p;
  for (int i = 1; i <= steps; ++i)
    p = o.update(std::uint16_t(std::lround(total_l * i / steps)),
                 std::uint16_t(std::lround(total_r * i / steps)), core::time_at(0.015 * i));
  EXPECT_NEAR(p.pose.x, R, 0.002);
  EXPECT_NEAR(p.pose.y, R, 0.002);
  EXPECT_NEAR(p.pose.theta, 3.14159265 / 2, 0.002);
}

}  // namespace
}  // namespace floorcast::roomba

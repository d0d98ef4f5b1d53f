#pragma GCC diagnostic ignored "-Wstringop-overflow"  // g++ 12 false positive, see oi_test.cpp
#include "floorcast/sim_roomba/oi_device.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace floorcast::sim_roomba {
namespace {

using roomba::Mode;
using Bytes = std::vector<std::uint8_t>;

struct Rig {
  OiDevice d;
  core::TimePoint t{};
  Bytes out;
  Rig() { d.advance(t, out); }  // the device counts time from its first advance
  void send(const Bytes& b) { d.receive(b, t, out); }
  void run(double s) {
    for (long i = 0, n = std::lround(s / 0.001); i < n; ++i) {
      t += std::chrono::milliseconds(1);
      d.advance(t, out);
    }
  }
};

TEST(OiDevice, ModesFollowTheSpec) {
  Rig r;
  EXPECT_EQ(r.d.mode(), Mode::off);
  r.send(roomba::encode_safe());  // ignored while off
  EXPECT_EQ(r.d.mode(), Mode::off);
  r.send(roomba::encode_start());
  EXPECT_EQ(r.d.mode(), Mode::passive);
  r.send(roomba::encode_drive_direct(100, 100));  // ignored in Passive
  EXPECT_EQ(r.d.right_mps(), 0.0);
  r.send(roomba::encode_safe());
  EXPECT_EQ(r.d.mode(), Mode::safe);
  r.send(roomba::encode_full());
  EXPECT_EQ(r.d.mode(), Mode::full);
  r.send(roomba::encode_stop());
  EXPECT_EQ(r.d.mode(), Mode::off);
  EXPECT_EQ(r.d.commands().size(), 6u);  // the Safe sent while off is recorded too
}

TEST(OiDevice, DriveRadiiAndEncoders) {
  Rig r;
  r.send(roomba::encode_start());
  r.send(roomba::encode_safe());
  r.send(roomba::encode_drive(200, roomba::kRadiusStraightAlt));
  EXPECT_DOUBLE_EQ(r.d.right_mps(), 0.2);
  EXPECT_DOUBLE_EQ(r.d.left_mps(), 0.2);
  r.run(1.0);
  const double m = roomba::WheelGeometry{}.metres_per_count();
  EXPECT_NEAR(r.d.sensors().left_encoder, 0.2 / m, 1.0);
  EXPECT_NEAR(r.d.true_pose().x, 0.2, 1e-6);
  r.send(roomba::encode_drive(-100, roomba::kRadiusTurnCw));
  EXPECT_DOUBLE_EQ(r.d.right_mps(), 0.1);
  EXPECT_DOUBLE_EQ(r.d.left_mps(), -0.1);
  r.send(roomba::encode_drive(100, -500));  // clockwise arc: right wheel slower
  EXPECT_NEAR(r.d.right_mps(), 0.1 * (-0.5 + 0.1175) / -0.5, 1e-12);
  EXPECT_NEAR(r.d.left_mps(), 0.1 * (-0.5 - 0.1175) / -0.5, 1e-12);
  // Backwards past zero: the counts wrap to 65535 and below.
  r.send(roomba::encode_drive_direct(-500, -500));
  r.run(1.0);
  EXPECT_GT(r.d.sensors().right_encoder, 60000);
}

TEST(OiDevice, ExternalWheelTravelOwnsTheEncoders) {
  Rig r;
  r.send(roomba::encode_start());
  r.send(roomba::encode_safe());
  r.send(roomba::encode_drive_direct(200, 200));
  r.run(0.5);
  const core::Pose2 before = r.d.true_pose();
  EXPECT_FALSE(r.d.external_motion());
  // The world simulator says how far the wheels turned; the commanded speeds move nothing.
  r.d.set_wheel_travel(1.0, -0.5);
  r.run(0.5);
  EXPECT_TRUE(r.d.external_motion());
  EXPECT_EQ(r.d.true_pose().x, before.x);
  const double m = roomba::WheelGeometry{}.metres_per_count();
  EXPECT_EQ(r.d.sensors().left_encoder, std::uint16_t(std::floor(1.0 / m)));
  EXPECT_EQ(r.d.sensors().right_encoder,
            std::uint16_t(std::int64_t(std::floor(-0.5 / m)) & 0xFFFF));
  EXPECT_DOUBLE_EQ(r.d.right_mps(), 0.2);  // still what the host commanded
  EXPECT_THROW(r.d.set_wheel_travel(std::nan(""), 0.0), core::Error);
}

TEST(OiDevice, StreamsEvery15msAndAnswersQueries) {
  Rig r;
  r.send(roomba::encode_start());
  r.send(roomba::encode_stream(roomba::kRuntimePackets));
  r.run(0.151);
  roomba::StreamParser p;
  int frames = 0;
  p.feed(r.out, [&](const roomba::Sensors& s) {
    ++frames;
    EXPECT_EQ(s.mode, Mode::passive);
  });
  EXPECT_EQ(frames, 10);
  // A caller 40 ms late gets the two frames it missed on its next calls, not a lost stream;
  // one a second late gets no burst of old frames.
  r.out.clear();
  r.t += std::chrono::milliseconds(40);
  r.d.advance(r.t, r.out);
  r.run(0.004);
  frames = 0;
  p.feed(r.out, [&](const roomba::Sensors&) { ++frames; });
  EXPECT_EQ(frames, 3);
  r.out.clear();
  r.t += std::chrono::seconds(1);
  r.d.advance(r.t, r.out);
  r.run(0.005);
  frames = 0;
  p.feed(r.out, [&](const roomba::Sensors&) { ++frames; });
  EXPECT_EQ(frames, 1);
  r.out.clear();
  r.send(roomba::encode_pause_resume_stream(false));
  r.run(0.1);
  EXPECT_TRUE(r.out.empty());
  r.send(roomba::encode_sensors(22));
  EXPECT_EQ(r.out, (Bytes{0x3E, 0x80}));  // 16000 mV
  r.out.clear();
  r.send(roomba::encode_query_list(roomba::kRuntimePackets));
  EXPECT_EQ(r.out.size(), roomba::query_response_size(roomba::kRuntimePackets));
}

TEST(OiDevice, SafeModeCliffDropsToPassiveFullDoesNot) {
  Rig r;
  r.send(roomba::encode_start());
  r.send(roomba::encode_safe());
  r.send(roomba::encode_drive_direct(100, 100));
  r.d.set_cliff(2, true);
  EXPECT_EQ(r.d.mode(), Mode::passive);
  EXPECT_EQ(r.d.right_mps(), 0.0);
  r.d.set_cliff(2, false);
  r.send(roomba::encode_full());
  r.send(roomba::encode_drive_direct(100, 100));
  r.d.set_wheel_drops(true, false);
  EXPECT_EQ(r.d.mode(), Mode::full);
  EXPECT_EQ(r.d.right_mps(), 0.1);
}

TEST(OiDevice, InjectedGarbageAndChecksumErrors) {
  Rig r;
  r.send(roomba::encode_start());
  r.send(roomba::encode_stream(roomba::kRuntimePackets));
  r.d.inject_garbage(50);
  r.d.inject_bad_checksums(2);
  r.run(0.0601);  // 4 frames
  roomba::StreamParser p;
  p.expect_payload_length(36);
  int frames = 0;
  p.feed(r.out, [&](const roomba::Sensors&) { ++frames; });
  EXPECT_EQ(frames, 2);
  EXPECT_EQ(p.stats().bad_checksum, 2u);
}

TEST(OiDevice, StallSilencesEverything) {
  Rig r;
  r.send(roomba::encode_start());
  r.send(roomba::encode_stream(roomba::kRuntimePackets));
  r.d.stall_until(r.t + core::seconds(0.1));
  r.run(0.09);
  r.send(roomba::encode_sensors(7));
  EXPECT_TRUE(r.out.empty());
  r.run(0.05);
  EXPECT_FALSE(r.out.empty());
}

}  // namespace
}  // namespace floorcast::sim_roomba

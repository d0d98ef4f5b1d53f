// scan_agreement on an analytic map: a rectangular room whose ranges are the exact ray-box
// distances, so every expected range is known in closed form.
#include "floorcast/robot/scan_agreement.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <numbers>

#include "analytic_room.hpp"

namespace floorcast::robot {
namespace {

using analytic::Room;

// 360 beams of 1 degree as the room gives them at `truth` (robot frame bearings).
mcl::SelectedBeams scan_at(const Room& room, const core::Pose2& truth) {
  mcl::SelectedBeams b(360);
  b.count = 360;
  for (int i = 0; i < 360; ++i) {
    const double bearing = i * std::numbers::pi / 180;
    b.bearing_rad[std::size_t(i)] = bearing;
    b.range_m[std::size_t(i)] = room.range_m(truth.position(), truth.theta + bearing);
    b.is_max[std::size_t(i)] = 0;
  }
  return b;
}

TEST(ScanAgreement, TheTruePoseHasNoBeamThroughAWall) {
  const Room room;
  const core::Pose2 truth{1.5, 1.2, 0.3};
  const auto a = scan_agreement(room, truth, scan_at(room, truth), {});
  EXPECT_EQ(a.usable, 360);
  EXPECT_EQ(a.through, 0);
  EXPECT_EQ(a.through_share(), 0.0);
}

TEST(ScanAgreement, AWrongPoseSeesThroughWallsAndTheShareCountsThem) {
  const Room room;
  const core::Pose2 truth{1.5, 1.2, 0.3}, wrong{4.5, 2.8, 0.3};
  const auto beams = scan_at(room, truth);
  AgreementConfig config;
  const auto a = scan_agreement(room, wrong, beams, config);
  // The reference: the same rule beam by beam, written out.
  int through = 0;
  for (int i = 0; i < 360; ++i) {
    const double e =
        room.range_m(wrong.position(), wrong.theta + beams.bearing_rad[std::size_t(i)]);
    if (beams.range_m[std::size_t(i)] > e + config.tolerance_m + config.tolerance_share * e)
      ++through;
  }
  EXPECT_EQ(a.through, through);
  EXPECT_GT(a.through_share(), 0.25);
}

TEST(ScanAgreement, ShortReadingsAreNoEvidence) {
  // A person beside the robot: a quarter of the beams end at 0.5 m. Short is always possible.
  const Room room;
  const core::Pose2 truth{3.0, 2.0, 0.0};
  auto beams = scan_at(room, truth);
  for (int i = 0; i < 90; ++i) beams.range_m[std::size_t(i)] = 0.5;
  EXPECT_EQ(scan_agreement(room, truth, beams, {}).through, 0);
}

TEST(ScanAgreement, NoReturnsAndBeamsOpenToTheMapsRangeAreNotCompared) {
  Room room;
  room.max_range = 2.0;  // most of the room is beyond the table's range from its middle
  const core::Pose2 truth{3.0, 2.0, 0.0};
  auto beams = scan_at(Room{}, truth);  // the real ranges, up to 3.6 m
  beams.is_max[0] = 1;
  AgreementConfig config;
  config.max_range_m = 2.0;
  const auto a = scan_agreement(room, truth, beams, config);
  EXPECT_EQ(a.through, 0);
  EXPECT_LT(a.usable, 360);
}

TEST(ScanAgreement, BeamsThroughAnOpeningAreNotCompared) {
  // The map closes a doorway in the east wall (x = 6, y in [1.5, 2.5]) with its wall line; the
  // LIDAR sees 3 m beyond it into the next module.
  const Room room;
  const core::Pose2 truth{5.0, 2.0, 0.0};
  auto beams = scan_at(room, truth);
  int into_door = 0;
  for (int i = 0; i < 360; ++i) {
    const double b = beams.bearing_rad[std::size_t(i)];
    const double y = 2.0 + std::tan(b) * 1.0;
    if (std::cos(b) > 0 && y > 1.5 && y < 2.5) {
      beams.range_m[std::size_t(i)] += 3.0;
      ++into_door;
    }
  }
  ASSERT_GT(into_door, 50);
  EXPECT_EQ(scan_agreement(room, truth, beams, {}).through, into_door);
  const Opening door{{6.0, 1.5}, {6.0, 2.5}};
  AgreementConfig config;
  config.openings = std::span(&door, 1);
  const auto a = scan_agreement(room, truth, beams, config);
  EXPECT_EQ(a.through, 0);
  EXPECT_LE(a.usable, 360 - into_door);
}

TEST(ScanAgreement, TheMountOffsetMovesTheLidarAndALidarInAWallIsAllThrough) {
  const Room room;
  const core::Pose2 robot{1.5, 1.2, std::numbers::pi / 2};
  // The LIDAR 0.2 m ahead of the robot centre: the scan is the room seen from (1.5, 1.4).
  const auto beams = scan_at(room, {1.5, 1.4, std::numbers::pi / 2});
  AgreementConfig config;
  config.mount_x_m = 0.2;
  EXPECT_EQ(scan_agreement(room, robot, beams, config).through, 0);
  // A robot 0.1 m from the west wall with the LIDAR 0.2 m towards it: inside the wall.
  config.mount_x_m = 0.2;
  const auto a = scan_agreement(room, {0.1, 2.0, std::numbers::pi}, beams, config);
  EXPECT_EQ(a.usable, 0);
  EXPECT_EQ(a.outside, 360);
  EXPECT_EQ(a.through_share(), 1.0);
}

}  // namespace
}  // namespace floorcast::robot

// compensate_motion against the world it was measured in: a rectangular room with exact ray-box
// ranges, a robot on a constant-twist arc (the exact motion of a differential drive at constant
// wheel speeds) measuring one node after another over the revolution, as an RPLIDAR does. The
// compensated readings must be what the room gives from the LIDAR's pose at the revolution's
// end, bearing for bearing.
#include "floorcast/robot/scan_motion.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <numbers>

#include "analytic_room.hpp"

namespace floorcast::robot {
namespace {

constexpr double kPi = std::numbers::pi;

// The room [0, 8] x [0, 5].
double room_range(core::Vec2 o, double theta) { return analytic::Room(8, 5).range_m(o, theta); }

// The pose after moving s of the way along the arc of forward speed v and turn rate w for time T.
core::Pose2 along_arc(const core::Pose2& start, double v, double w, double T, double s) {
  const double th = w * T * s, d = v * T * s;
  const core::Pose2 step =
      std::abs(th) < 1e-12 ? core::Pose2{d, 0, 0}
                           : core::Pose2{d / th * std::sin(th), d / th * (1 - std::cos(th)), th};
  return start.compose(step);
}

struct Revolution {
  io::Scan scan;
  core::Pose2 end_lidar;     // the LIDAR at the last node, in the room
  core::Pose2 start_in_end;  // the robot's start pose in its end frame
};

// n nodes, node i measured at fraction i / (n - 1) of the revolution, at bearing i * 360 / n
// degrees in the LIDAR frame; every `gap`-th node a no-return.
Revolution measure(const core::Pose2& start, double v, double w, const core::Pose2& mount, int n,
                   int gap = 0) {
  Revolution r;
  r.scan.reserve(std::size_t(n));
  const double T = 0.1;  // an A1 at 10 Hz
  for (int i = 0; i < n; ++i) {
    const double f = double(i) / double(n - 1);
    const core::Pose2 lidar = along_arc(start, v, w, T, f).compose(mount);
    const double b = core::wrap_angle(2 * kPi * i / n);
    const bool none = gap > 0 && i % gap == 0;
    r.scan.push(float(b), none ? 0.0f : float(room_range(lidar.position(), lidar.theta + b)));
  }
  const core::Pose2 end = along_arc(start, v, w, T, 1.0);
  r.end_lidar = end.compose(mount);
  r.start_in_end = end.between(start);
  return r;
}

// The largest |range - the room's range at the same bearing from the end pose|, over the
// returns away from the room's corners (where a tenth of a degree moves a range by metres).
double worst_error(const Revolution& r) {
  double worst = 0;
  for (std::size_t i = 0; i < r.scan.size(); ++i) {
    if (!(r.scan.range_m[i] > 0)) continue;
    const double b = r.scan.bearing_rad[i];
    const double e0 = room_range(r.end_lidar.position(), r.end_lidar.theta + b);
    const double e1 = room_range(r.end_lidar.position(), r.end_lidar.theta + b + 0.01);
    const double e2 = room_range(r.end_lidar.position(), r.end_lidar.theta + b - 0.01);
    if (std::abs(e1 - e0) > 0.2 || std::abs(e2 - e0) > 0.2) continue;  // a corner
    worst = std::max(worst, std::abs(double(r.scan.range_m[i]) - e0));
  }
  return worst;
}

TEST(ScanMotion, ATurningDrivingRobotsScanIsTheScanAtTheRevolutionsEnd) {
  const core::Pose2 start{3.0, 2.0, 0.4};
  for (const core::Pose2 mount : {core::Pose2{0, 0, 0}, core::Pose2{0.12, -0.03, 0.05}}) {
    for (const double w : {1.2, -0.8, 0.0}) {
      Revolution r = measure(start, 0.35, w, mount, 360);
      const double skewed = worst_error(r);
      compensate_motion(r.scan, r.start_in_end, mount);
      const double compensated = worst_error(r);
      SCOPED_TRACE(testing::Message() << "w " << w << " mount " << mount.x);
      // Linear interpolation of the relative pose against the true arc: < 1 mm over 0.1 s;
      // the float ranges round at 0.5 um. Uncompensated, the skew is tens of centimetres.
      EXPECT_LT(compensated, 2e-3);
      EXPECT_GT(skewed, w != 0 ? 0.1 : 0.02);
      EXPECT_FALSE(r.scan.uniform);
    }
  }
}

TEST(ScanMotion, ANoReturnTurnsWithTheRobotAndStaysANoReturn) {
  const core::Pose2 mount{0.1, 0, 0};
  Revolution r = measure({3.0, 2.0, 0.0}, 0.0, 1.0, mount, 100, 10);
  const io::Scan before = r.scan;
  compensate_motion(r.scan, r.start_in_end, mount);
  // Node 0 is the first: the whole revolution's turn (0.1 rad) behind the end frame.
  EXPECT_EQ(r.scan.range_m[0], 0.0f);
  EXPECT_NEAR(core::wrap_angle(r.scan.bearing_rad[0] - before.bearing_rad[0]), -0.1, 1e-6);
  EXPECT_EQ(r.scan.range_m[10], 0.0f);
  EXPECT_NEAR(core::wrap_angle(r.scan.bearing_rad[10] - before.bearing_rad[10]),
              -0.1 * (1 - 10.0 / 99), 1e-6);
  EXPECT_EQ(r.scan.bearing_rad[99], before.bearing_rad[99]);  // the last node is at the end
  EXPECT_LT(worst_error(r), 2e-3);
}

TEST(ScanMotion, AStandingRobotsScanIsLeftAsItCame) {
  Revolution r = measure({3.0, 2.0, 0.0}, 0.0, 0.0, {0.1, 0, 0}, 360);
  r.scan.uniform = io::UniformBearings{0.0, 2 * kPi / 360};
  const io::Scan before = r.scan;
  compensate_motion(r.scan, {}, {0.1, 0, 0});
  EXPECT_EQ(r.scan.bearing_rad, before.bearing_rad);
  EXPECT_EQ(r.scan.range_m, before.range_m);
  EXPECT_TRUE(r.scan.uniform);
}

}  // namespace
}  // namespace floorcast::robot

#include "floorcast/replay/from_data.hpp"

#include <gtest/gtest.h>

#include <numbers>

#include "floorcast/mcl/rng.hpp"
#include "floorcast/replay/replay.hpp"
#include "floorcast/replay_testing/synthetic_log.hpp"

namespace floorcast::replay {
namespace {

using mcl::testing::InMemoryTable;
using mcl::testing::SyntheticGrid;
using testing::drive_log;
using testing::small_room;

constexpr double kDeg = std::numbers::pi / 180.0;

// A log whose laser poses are the robot's odometry poses moved by `mount`, plus `jitter` (m,
// rad) of uniform noise per scan: a raw CARMEN log (jitter 0) or one whose laser poses were
// corrected (jitter of centimetres).
logs::Log log_with_mount(const core::Pose2& mount, double jitter) {
  logs::Log log;
  mcl::Rng rng(5);
  for (int i = 0; i < 40; ++i) {
    logs::ScanRecord s;
    const core::Pose2 robot{0.1 * i, 0.05 * i, 0.03 * i};
    s.odometry = robot;
    const core::Pose2 j{jitter * rng.uniform(-1, 1), jitter * rng.uniform(-1, 1),
                        jitter * rng.uniform(-1, 1)};
    s.reference = robot.compose(mount).compose(j);
    s.ranges = {1.0f, 2.0f};
    s.angle_increment_rad = kDeg;
    log.scans.push_back(s);
  }
  return log;
}

TEST(FromData, ARigidLaserToRobotOffsetIsTheMount) {
  const core::Pose2 mount{0.087, -0.01, 2 * kDeg};
  const MountFromLog m = derive_mount(log_with_mount(mount, 0.0));
  EXPECT_EQ(m.scans_with_both, 40u);
  ASSERT_TRUE(m.rigid) << m.describe();
  EXPECT_NEAR(m.offset.x, 0.087, 1e-9);
  EXPECT_NEAR(m.offset.y, -0.01, 1e-9);
  EXPECT_NEAR(m.offset.theta, 2 * kDeg, 1e-9);
  EXPECT_NE(m.describe().find("one rigid mount"), std::string::npos) << m.describe();

  // A configured mount within 2 cm and 1 degree agrees; 3 cm or 1.5 degrees off is reported.
  mcl::SensorConfig c;
  c.mount_x_m = 0.08;
  c.mount_y_m = -0.01;
  c.mount_yaw_rad = 2.5 * kDeg;
  EXPECT_EQ(mount_contradiction(m, c), "");
  c.mount_x_m = 0.057;
  EXPECT_NE(mount_contradiction(m, c).find("contradicts the log's (0.087 m, -0.010 m, 2.00 deg)"),
            std::string::npos)
      << mount_contradiction(m, c);
  c.mount_x_m = 0.087;
  c.mount_yaw_rad = 3.6 * kDeg;
  EXPECT_NE(mount_contradiction(m, c), "");
}

TEST(FromData, AWanderingOffsetIsNoMount) {
  // Corrected laser poses beside raw odometry: the difference moves by centimetres.
  const MountFromLog m = derive_mount(log_with_mount({0.087, 0, 0}, 0.05));
  EXPECT_EQ(m.scans_with_both, 40u);
  EXPECT_FALSE(m.rigid);
  EXPECT_NE(m.describe().find("no mount derived"), std::string::npos) << m.describe();
  mcl::SensorConfig c;
  EXPECT_EQ(mount_contradiction(m, c), "");  // nothing to contradict
  // The shared logs carry the laser pose twice: the same pose, mount 0.
  const MountFromLog same = derive_mount(log_with_mount({}, 0.0));
  EXPECT_TRUE(same.rigid);
  EXPECT_NE(same.describe().find("the same on all 40 scans"), std::string::npos) << same.describe();
  // No robot pose at all.
  logs::Log bare = log_with_mount({}, 0.0);
  for (auto& s : bare.scans) s.odometry.reset();
  EXPECT_EQ(derive_mount(bare).scans_with_both, 0u);
  EXPECT_FALSE(derive_mount(bare).rigid);
}

TEST(FromData, BeamLayoutOfTheScans) {
  const SyntheticGrid g = small_room();
  logs::Log log = drive_log(g);
  BeamLayout b = beam_layout(log);
  EXPECT_TRUE(b.uniform);
  EXPECT_EQ(b.max_readings, 360u);
  EXPECT_NE(b.describe().find("-180.00 .. 179.00 deg every 1.000 deg"), std::string::npos)
      << b.describe();
  log.scans[3].ranges.resize(180);
  b = beam_layout(log);
  EXPECT_FALSE(b.uniform);
  EXPECT_EQ(b.min_readings, 180u);
}

// The scans agree with their own building's table, and hardly with another's: replay warns.
TEST(FromData, AForeignTableIsNoticedFromTheFirstScans) {
  const SyntheticGrid g = small_room();
  const InMemoryTable own(g, 360, 12.0, 0.001);
  SyntheticGrid other(50, 70, 0.1, {2.0, -1.0});
  other.border();
  other.box(5, 12, 30, 40);
  other.box(25, 45, 8, 16);
  other.box(30, 38, 50, 66);
  const InMemoryTable foreign(other, 360, 12.0, 0.001);
  const logs::Log log = drive_log(g);
  const auto ref = reference_track(log);
  mcl::SensorConfig sensor;
  const Agreement a = scan_agreement(log, 0, ref, own.view, sensor);
  EXPECT_EQ(a.scans, Agreement::kWindowScans);
  EXPECT_GT(a.share(), 0.9);
  EXPECT_EQ(agreement_warning(a), "");
  const Agreement b = scan_agreement(log, 0, ref, foreign.view, sensor);
  EXPECT_LT(b.share(), Agreement::kWarnBelow);
  EXPECT_NE(agreement_warning(b).find("agree with the table"), std::string::npos);

  // Through replay: the global filter on the foreign table settles somewhere, and the scans
  // disagree with it there.
  ReplayOptions o;
  o.global = true;
  o.config.particles.max_count = 1000;
  const ReplayResult own_run = replay_log(log, own.view, o);
  EXPECT_TRUE(own_run.warnings.empty()) << own_run.warnings.front();
  const ReplayResult foreign_run = replay_log(log, foreign.view, o);
  ASSERT_EQ(foreign_run.warnings.size(), 1u);
  EXPECT_NE(foreign_run.warnings[0].find("is this log from the table's building?"),
            std::string::npos);
}

}  // namespace
}  // namespace floorcast::replay

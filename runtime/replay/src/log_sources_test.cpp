#include "floorcast/replay/log_sources.hpp"

#include <gtest/gtest.h>

#include <numbers>

#include "floorcast/core/error.hpp"
#include "floorcast/mcl/particle_filter.hpp"
#include "floorcast/replay/replay.hpp"
#include "floorcast/replay_testing/synthetic_log.hpp"

namespace floorcast::replay {
namespace {

logs::Log two_scans() {
  logs::Log log;
  log.odometry.push_back({core::time_at(1.0), {0, 0, 0}, 0, 0});
  log.odometry.push_back({core::time_at(2.0), {1, 0, 0}, 0, 0});
  logs::ScanRecord s;
  s.stamp = core::time_at(1.5);
  s.angle_min_rad = -std::numbers::pi / 2;
  s.angle_increment_rad = std::numbers::pi / 180;
  s.ranges = {1.0f, 0.0f, 2.0f};
  s.reference = core::Pose2{5, 5, 0};
  log.scans.push_back(s);
  s.stamp = core::time_at(1.75);
  s.odometry = core::Pose2{7, 8, 0.5};  // CARMEN: the odometry pose stored with the scan
  s.reference = core::Pose2{5.5, 5, 0.1};
  log.scans.push_back(s);
  return log;
}

TEST(LogSources, PresentTheScansOdometryAndTimeThroughTheSeams) {
  const logs::Log log = two_scans();
  LogScanSource scans(log, 0, 2);
  const LogClock clock(scans);
  LogOdometry odo(log, scans);
  EXPECT_EQ(clock.now(), core::TimePoint{});
  EXPECT_FALSE(odo.poll().valid);  // before the first scan

  io::Scan s(8);
  ASSERT_TRUE(scans.next(core::TimePoint{}, s));
  EXPECT_EQ(s.stamp, core::time_at(1.5));
  EXPECT_EQ(clock.now(), core::time_at(1.5));
  EXPECT_EQ(s.sequence, 0u);
  ASSERT_TRUE(s.uniform);
  EXPECT_EQ(s.uniform->angle_min_rad, log.scans[0].angle_min_rad);  // exact, not via float
  EXPECT_EQ(s.uniform->angle_increment_rad, log.scans[0].angle_increment_rad);
  EXPECT_EQ(s.range_m, log.scans[0].ranges);
  ASSERT_EQ(s.bearing_rad.size(), 3u);
  EXPECT_FLOAT_EQ(s.bearing_rad[2], float(-std::numbers::pi / 2 + 2 * std::numbers::pi / 180));
  io::BaseState b = odo.poll();
  EXPECT_TRUE(b.valid);
  EXPECT_EQ(b.stamp, core::time_at(1.5));
  EXPECT_NEAR(b.odometry.x, 0.5, 1e-12);  // ODOM interpolated at the scan

  ASSERT_TRUE(scans.next(core::TimePoint{}, s));
  EXPECT_EQ(scans.current_index(), 1u);
  EXPECT_DOUBLE_EQ(odo.poll().odometry.y, 8.0);    // the scan's own odometry pose
  EXPECT_FALSE(scans.next(core::TimePoint{}, s));  // the end
  EXPECT_THROW(LogScanSource(log, 1, 3), core::Error);
}

TEST(LogSources, ReferenceOdometryFollowsTheReferenceOncePerScan) {
  const logs::Log log = two_scans();
  mcl::MotionConfig quiet;
  quiet.alpha1 = quiet.alpha2 = quiet.alpha3 = quiet.alpha4 = 0;
  LogScanSource scans(log, 0, 2);
  ReferenceOdometry odo(scans, quiet, 1);
  io::Scan s;
  scans.next(core::TimePoint{}, s);
  EXPECT_DOUBLE_EQ(odo.poll().odometry.x, 0.0);  // the synthetic frame starts at 0, 0, 0
  scans.next(core::TimePoint{}, s);
  const core::Pose2 a = odo.poll().odometry, again = odo.poll().odometry;  // one step per scan
  EXPECT_NEAR(a.x, 0.5, 1e-12);
  EXPECT_NEAR(a.theta, 0.1, 1e-12);
  EXPECT_EQ(a.x, again.x);

  logs::Log bare = two_scans();
  bare.scans[1].reference.reset();
  LogScanSource bs(bare, 0, 2);
  ReferenceOdometry bo(bs, quiet, 1);
  bs.next(core::TimePoint{}, s);
  bo.poll();
  bs.next(core::TimePoint{}, s);
  try {
    bo.poll();
    ADD_FAILURE() << "no error";
  } catch (const core::Error& e) {
    EXPECT_NE(std::string(e.what()).find("scan 1 has no reference pose"), std::string::npos)
        << e.what();
  }
}

// The loop over log-backed sources computes what the filter computes when fed the log
// directly: the same poses, bit for bit (the restructuring changed no result).
TEST(LogSources, ReplayThroughTheLoopEqualsTheFilterFedDirectly) {
  const auto g = testing::small_room();
  const mcl::testing::InMemoryTable t(g, 360, 12.0, 0.001);
  const logs::Log log = testing::drive_log(g);
  ReplayOptions o;
  o.config.gating.min_distance_m = 0.3;  // 0.2 m between scans: every other one gated out
  o.first_scan = 3;
  o.max_scans = 40;
  const ReplayResult r = replay_log(log, t.view, o);
  ASSERT_EQ(r.track.size(), 40u);

  mcl::ParticleFilter f(o.config, t.view);
  const Eigen::Vector3d var = o.initial_sigma.cwiseProduct(o.initial_sigma);
  f.init_gaussian(*log.scans[3].reference, var.asDiagonal());
  std::size_t updates = 0;
  for (std::size_t i = 3; i < 43; ++i) {
    const logs::ScanRecord& s = log.scans[i];
    updates += f.update(logs::odometry_at(log.odometry, s.stamp),
                        {s.angle_min_rad, s.angle_increment_rad, s.ranges});
    const auto& row = r.track[i - 3];
    EXPECT_EQ(row.stamp, s.stamp);
    EXPECT_EQ(row.pose.x, f.estimate().pose.x) << i;
    EXPECT_EQ(row.pose.y, f.estimate().pose.y) << i;
    EXPECT_EQ(row.pose.theta, f.estimate().pose.theta) << i;
    EXPECT_EQ(r.lost[i - 3], f.estimate().lost) << i;
  }
  EXPECT_EQ(r.updates, updates);
  EXPECT_LT(updates, 40u);
}

}  // namespace
}  // namespace floorcast::replay

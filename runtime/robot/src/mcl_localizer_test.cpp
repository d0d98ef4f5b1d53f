#include "floorcast/robot/mcl_localizer.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "floorcast/core/error.hpp"
#include "floorcast/mcl/rng.hpp"
#include "floorcast/mcl_testing/test_table.hpp"

namespace floorcast::robot {
namespace {

using mcl::testing::InMemoryTable;
using mcl::testing::SyntheticGrid;

SyntheticGrid room() {
  SyntheticGrid g(40, 60, 0.1, {0.0, 0.0});
  g.border();
  g.box(10, 15, 18, 22);
  g.box(25, 40, 32, 50);
  return g;
}

// A scan that states its spacing is handed to the filter as it is: the source's doubles, its
// ranges in place.
TEST(MclLocalizer, ViewsAUniformScanWithoutCopying) {
  const SyntheticGrid g = room();
  const InMemoryTable t(g, 360, 12.0);
  MclLocalizer loc(mcl::MclConfig{}, t.view);
  io::Scan s;
  s.uniform = io::UniformBearings{-1.5707963267948966, 0.017453292519943295};
  for (int i = 0; i < 180; ++i) s.push(float(-1.5707963267948966 + i * 0.017453292519943295), 2.0f);
  const mcl::ScanView v = loc.view_of(s);
  EXPECT_EQ(v.angle_min_rad, s.uniform->angle_min_rad);
  EXPECT_EQ(v.angle_increment_rad, s.uniform->angle_increment_rad);
  EXPECT_EQ(v.ranges.data(), s.range_m.data());
  EXPECT_EQ(v.ranges.size(), 180u);
}

// Irregular bearings (the RPLIDAR's) are binned: the valid reading nearest a bin's centre wins,
// no-returns never displace a reading, bearings wrap around the turn.
TEST(MclLocalizer, BinsIrregularBearings) {
  const SyntheticGrid g = room();
  const InMemoryTable t(g, 360, 12.0);
  MclLocalizer loc(mcl::MclConfig{}, t.view, 4);  // bins at 0, 90, 180, 270 degrees
  const double d = std::numbers::pi / 180;
  io::Scan s;
  s.push(float(10 * d), 1.0f);    // bin 0, 10 degrees off
  s.push(float(-3 * d), 1.5f);    // bin 0, 3 degrees off: wins
  s.push(float(95 * d), 2.0f);    // bin 1
  s.push(float(91 * d), 0.0f);    // bin 1, nearer but no return: ignored
  s.push(float(-100 * d), 3.0f);  // -100 = 260 degrees: bin 3
  s.push(float(359 * d), 4.0f);   // bin 0 again, 1 degree off: wins
  const mcl::ScanView v = loc.view_of(s);
  EXPECT_EQ(v.angle_min_rad, 0.0);
  EXPECT_NEAR(v.angle_increment_rad, std::numbers::pi / 2, 1e-15);
  ASSERT_EQ(v.ranges.size(), 4u);
  EXPECT_EQ(v.ranges[0], 4.0f);
  EXPECT_EQ(v.ranges[1], 2.0f);
  EXPECT_EQ(v.ranges[2], 0.0f);  // nothing there: no return
  EXPECT_EQ(v.ranges[3], 3.0f);
  // The next scan starts from empty bins.
  io::Scan e;
  e.push(float(180 * d), 5.0f);
  const mcl::ScanView w = loc.view_of(e);
  EXPECT_EQ(w.ranges[0], 0.0f);
  EXPECT_EQ(w.ranges[2], 5.0f);
  EXPECT_THROW(MclLocalizer(mcl::MclConfig{}, t.view, 0), core::Error);
}

// Through the seam, irregular bearings localize: a robot standing still, scans at jittered
// bearings, the estimate converges to the truth.
TEST(MclLocalizer, LocalizesFromIrregularScans) {
  const SyntheticGrid g = room();
  const InMemoryTable t(g, 360, 12.0);
  mcl::MclConfig c;
  c.gating.min_distance_m = 0;
  c.gating.min_angle_rad = 0;
  c.particles.count = 3000;  // standing still, nothing diffuses: the cloud must hold the pose
  MclLocalizer loc(c, t.view);
  const core::Pose2 truth{3.0, 1.2, 0.4};
  loc.filter().init_gaussian({3.2, 1.0, 0.45}, Eigen::Vector3d(0.04, 0.04, 0.01).asDiagonal());
  mcl::Rng rng(11);
  Estimate e;
  const casters::GridDdaCaster dda = mcl::testing::exact_caster(g, 12.0);
  for (int k = 0; k < 10; ++k) {
    io::Scan s;
    s.stamp = core::time_at(0.2 * k);
    for (int i = 0; i < 360; ++i) {
      const double b = -std::numbers::pi + (i + rng.uniform(-0.4, 0.4)) * std::numbers::pi / 180;
      const double r = dda.range_m(truth.position(), truth.theta + b);
      s.push(float(b), r < 12.0 ? float(r + 0.01 * rng.normal()) : 0.0f);
    }
    e = loc.update({0, 0, 0}, s);
    EXPECT_EQ(e.stamp, s.stamp);
  }
  EXPECT_TRUE(e.updated);
  // Within the spacing of the initial cloud's particles near the truth (3000 over a 20 cm,
  // 6 degree spread, and the table's 10 cm cells).
  EXPECT_NEAR(e.pose.x, truth.x, 0.08);
  EXPECT_NEAR(e.pose.y, truth.y, 0.08);
  EXPECT_NEAR(core::angle_diff(e.pose.theta, truth.theta), 0.0, 3 * std::numbers::pi / 180);
  EXPECT_GT(e.covariance(0, 0), 0.0);
}

}  // namespace
}  // namespace floorcast::robot

// Property test (issue 14): whatever the map, the scans and the cloud, the filter's estimate is
// finite. Random maps (boxes in a walled room, cast to a random max range), random scans mixing
// true ranges, no-returns, max-range readings, readings beyond the table's range, NaN and inf
// (the log readers refuse those; the filter must not trust them either), empty scans and scans
// without one usable beam, random odometry including jumps, and degenerate clouds (all
// particles on one pose, or far outside the map).
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <numbers>
#include <vector>

#include "floorcast/mcl/particle_filter.hpp"
#include "floorcast/mcl/rng.hpp"
#include "floorcast/mcl_testing/test_table.hpp"

namespace floorcast::mcl {
namespace {

bool finite(const core::Pose2& p) {
  return std::isfinite(p.x) && std::isfinite(p.y) && std::isfinite(p.theta);
}

TEST(FiniteEstimate, RandomMapsScansAndCloudsNeverGiveANonFiniteEstimate) {
  Rng rng(2026);
  int maps = 0, updates = 0;
  for (int trial = 0; trial < 12; ++trial) {
    const int rows = 20 + int(rng.uniform() * 30), cols = 20 + int(rng.uniform() * 30);
    testing::SyntheticGrid g(rows, cols, 0.1);
    g.border();
    for (int b = 0; b < 4; ++b) {
      const int r0 = 2 + int(rng.uniform() * (rows - 8)), c0 = 2 + int(rng.uniform() * (cols - 8));
      g.box(r0, c0, r0 + 1 + int(rng.uniform() * 3), c0 + 1 + int(rng.uniform() * 3));
    }
    const double table_max = 2.0 + rng.uniform() * 18.0;
    const testing::InMemoryTable t(g, 360, table_max, 0.001);
    MclConfig c;
    c.particles.count = 200;
    c.particles.min_count = 100;
    c.particles.max_count = 2000;
    c.particles.kld = trial % 2 == 0;
    c.sensor.model = trial % 3 == 0 ? SensorModelKind::LikelihoodField : SensorModelKind::Beam;
    c.sensor.use_max_readings = trial % 4 == 1;
    if (c.sensor.use_max_readings) {
      c.sensor.z_max = 0.05;
      c.sensor.z_rand = 0.05;
    }
    // Half the trials with a sensor shorter than the table (a 20 m table under a 12 m sensor:
    // expected ranges far beyond z_max, where p_hit was NaN).
    if (trial % 2 == 1) c.sensor.max_range_m = 0.5 * table_max;
    c.gating.min_distance_m = 0;
    c.gating.min_angle_rad = 0;
    c.seed = std::uint64_t(trial) + 1;
    ParticleFilter f(c, t.view);
    switch (trial % 3) {
      case 0:
        f.init_global();
        break;
      case 1:
        f.init_gaussian({rows * 0.05, cols * 0.05, 1.0}, Eigen::Matrix3d::Identity() * 0.5);
        break;
      default: {  // degenerate: every particle on one pose, 40 m outside the map
        const std::vector<core::Pose2> same(50, core::Pose2{40, -40, 0});
        f.set_particles(same);
      }
    }
    ++maps;
    core::Pose2 odom;
    for (int step = 0; step < 40; ++step) {
      const double jump = rng.uniform() < 0.1 ? 5.0 : 0.2;
      odom = odom.compose(
          {jump * rng.uniform(), 0.1 * (rng.uniform() - 0.5), (rng.uniform() - 0.5) * 2.0});
      const int n = rng.uniform() < 0.1 ? 0 : 1 + int(rng.uniform() * 400);
      std::vector<float> ranges(static_cast<std::size_t>(n), 0.0f);
      const int kind = int(rng.uniform() * 4);  // per scan: mostly sane, or all of one bad kind
      for (float& r : ranges) {
        const double u = rng.uniform();
        if (kind == 1)
          r = 0.0f;  // no returns
        else if (kind == 2)
          r = float(table_max + 5.0);  // beyond the table
        else if (u < 0.1)
          r = std::numeric_limits<float>::quiet_NaN();
        else if (u < 0.15)
          r = std::numeric_limits<float>::infinity();
        else if (u < 0.25)
          r = 0.0f;
        else if (u < 0.35)
          r = float(c.sensor.max_range_m > 0 ? c.sensor.max_range_m : table_max);
        else if (u < 0.4)
          r = -1.0f;
        else
          r = float(rng.uniform() * table_max * 1.5);
      }
      f.update(odom, ScanView{-std::numbers::pi, 2 * std::numbers::pi / std::max(n, 1), ranges});
      ++updates;
      const Estimate& e = f.estimate();
      ASSERT_TRUE(finite(e.pose)) << "trial " << trial << " step " << step;
      ASSERT_TRUE(e.covariance.allFinite()) << "trial " << trial << " step " << step;
      ASSERT_TRUE(std::isfinite(e.lost)) << "trial " << trial << " step " << step;
      for (int i = 0; i < f.size(); ++i) ASSERT_TRUE(std::isfinite(f.weight(i)));
    }
  }
  EXPECT_EQ(maps, 12);
  EXPECT_EQ(updates, 12 * 40);
}

}  // namespace
}  // namespace floorcast::mcl

#include "floorcast/replay/replay_picture.hpp"

#include <gtest/gtest.h>

#include "floorcast/replay_testing/synthetic_log.hpp"

namespace floorcast::replay {
namespace {

namespace pic = floorcast::picture;

bool same(pic::Rgb a, pic::Rgb b) { return a.r == b.r && a.g == b.g && a.b == b.b; }

// A global run on the small room: the map from the cast mask, the reference, the estimate from
// convergence on, a snapshot's particles, and a legend row below the map.
TEST(ReplayPicture, DrawsTheMapTracksCloudAndConvergence) {
  const auto g = testing::small_room();  // 7 x 5 m at 10 cm, origin (2, -1)
  const mcl::testing::InMemoryTable t(g, 360, 12.0, 0.001);
  const logs::Log log = testing::drive_log(g);
  ReplayOptions o;
  o.global = true;
  o.config.particles.count = 3000;
  o.config.gating.min_distance_m = 0.0;
  o.snapshot_scans = {0, 30};
  const ReplayResult res = replay_log(log, t.view, o);
  ASSERT_TRUE(res.convergence);
  EXPECT_LT(res.convergence->scan, 20u);
  EXPECT_EQ(res.convergence->row, res.convergence->scan);
  ASSERT_EQ(res.snapshots.size(), 2u);
  EXPECT_EQ(res.snapshots[0].scan, 0u);
  EXPECT_EQ(res.snapshots[0].poses.size(), res.snapshots[0].weights.size());
  EXPECT_GE(res.snapshots[0].poses.size(), 3000u);
  // The track carries the estimate's covariance and health.
  ASSERT_TRUE(res.track.back().health);
  EXPECT_GT(res.track.back().health->cov_xx, 0.0);
  EXPECT_EQ(res.track.back().health->lost, res.lost.back());
  const std::string said = describe_convergence(res);
  EXPECT_EQ(said.rfind("floorcast replay: converged at scan ", 0), 0u) << said;
  EXPECT_NE(said.find("from the reference"), std::string::npos) << said;

  const pic::Canvas c = draw_replay(t.view, res, reference_track(log), 1600);
  // 4 pixels per 10 cm cell at most: 280 x 200 for the map, plus the legend row.
  ASSERT_EQ(c.width(), 280);
  ASSERT_EQ(c.height(), 200 + 14);
  const pic::MapCanvas m(const_cast<pic::Canvas&>(c), {2.0, -1.0 - 14 / 40.0}, 40.0);
  auto at = [&](double x, double y) { return c.at(int(m.px(x)), int(m.py(y))); };
  EXPECT_TRUE(same(at(2.02, 0.5), kUnknownColour));  // the outer wall's cells
  int walls = 0, estimate = 0, reference = 0, particles = 0;
  for (int y = 0; y < 200; ++y)
    for (int x = 0; x < c.width(); ++x) {
      walls += same(c.at(x, y), kWallColour);
      estimate += same(c.at(x, y), kEstimateColour);
      reference += same(c.at(x, y), kReferenceColour);
      particles += same(c.at(x, y), kParticleColour);
    }
  EXPECT_GT(walls, 500);
  EXPECT_GT(estimate, 100);
  EXPECT_GT(reference, 100);
  EXPECT_GT(particles, 100);
  // Snapshots outside the replayed scans are refused.
  o.snapshot_scans = {60};
  EXPECT_THROW(replay_log(log, t.view, o), core::Error);
}

TEST(ReplayPicture, ATrackingRunSaysNothingConvergedAndStillDraws) {
  const auto g = testing::small_room();
  const mcl::testing::InMemoryTable t(g, 360, 12.0, 0.001);
  const logs::Log log = testing::drive_log(g);
  ReplayOptions o;
  o.max_scans = 10;
  const ReplayResult res = replay_log(log, t.view, o);
  EXPECT_FALSE(res.convergence);
  EXPECT_EQ(describe_convergence(res),
            "floorcast replay: global localization did not converge in 10 scans\n");
  const pic::Canvas c = draw_replay(t.view, res, {}, 100);
  EXPECT_EQ(c.width(), 100);
}

}  // namespace
}  // namespace floorcast::replay

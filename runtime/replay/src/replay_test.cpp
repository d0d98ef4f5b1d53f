#include "floorcast/replay/replay.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "floorcast/core/error.hpp"
#include "floorcast/mcl/rng.hpp"
#include "floorcast/replay_testing/synthetic_log.hpp"
#include "floorcast/replay_testing/table_file.hpp"
#include "floorcast/testing/testing.hpp"

namespace floorcast::replay {
namespace {

using mcl::testing::InMemoryTable;
using mcl::testing::SyntheticGrid;
using testing::drive_log;
using testing::small_room;

TEST(Replay, TracksASyntheticLogThroughTheMappedTable) {
  const SyntheticGrid g = small_room();
  const InMemoryTable t(g, 360, 12.0, 0.001);
  floorcast::testing::TempDir dir;
  testing::write_table_file(dir / "rays.h5", t);
  const artifacts::RayTable table = artifacts::RayTable::open(dir / "rays.h5");
  const artifacts::RayTableView& view = table.view();
  EXPECT_EQ(view.geometry(), g.geometry);
  EXPECT_EQ(view.raw(123, 45), t.view.raw(123, 45));

  // The floorcast log goes through its file format too.
  const logs::Log original = drive_log(g);
  logs::write_floorcast_log_file(dir / "drive.log", original);
  const logs::Log log = logs::read_log_file(dir / "drive.log");
  ReplayOptions o;
  o.config.gating.min_distance_m = 0.0;
  const auto res = replay_log(log, view, o);
  ASSERT_EQ(res.track.size(), log.scans.size());
  EXPECT_EQ(res.updates, log.scans.size());
  const auto ref = reference_track(log);
  const auto e = logs::evaluate_track(res.track, ref);
  EXPECT_TRUE(e.converged);
  EXPECT_LT(e.position_rmse_m, 0.05);
  EXPECT_LT(e.heading_rmse_rad, 2 * std::numbers::pi / 180);

  // Odometry rebuilt from the reference increments with noise, and a global start.
  o.odometry = OdometrySource::Reference;
  o.global = true;
  o.config.particles.count = 5000;
  const auto res2 = replay_log(log, view, o);
  const auto e2 = logs::evaluate_track(res2.track, ref);
  EXPECT_TRUE(e2.converged);
  EXPECT_LT(e2.rows_to_converge, 15u);
  EXPECT_LT(e2.position_rmse_m, 0.08);
}

TEST(Replay, RefusesWhatItCannotReplay) {
  const SyntheticGrid g = small_room();
  const InMemoryTable t(g, 360, 12.0, 0.001);
  EXPECT_THROW(replay_log(logs::Log{}, t.view, ReplayOptions{}), core::Error);
  logs::Log log = drive_log(g);
  for (auto& s : log.scans) s.reference.reset();
  EXPECT_THROW(replay_log(log, t.view, ReplayOptions{}), core::Error);  // no initial pose
  ReplayOptions o;
  o.odometry = OdometrySource::Reference;
  o.global = true;
  EXPECT_THROW(replay_log(log, t.view, o), core::Error);  // no reference to rebuild odometry from
}

// Issue 16: a start 1000 km off a 7 x 5 m map, a start in a wall, negative standard deviations
// and negative odometry noise (which turned 39 of 40 rows NaN) are refused before a track.
TEST(Replay, RefusesAStartOffTheMapAndOptionsOutOfRange) {
  const SyntheticGrid g = small_room();
  const InMemoryTable t(g, 360, 12.0, 0.001);
  const logs::Log log = drive_log(g);
  auto error_of = [&](const ReplayOptions& o) {
    try {
      replay_log(log, t.view, o);
    } catch (const core::Error& e) {
      return std::string(e.what());
    }
    return std::string("replayed");
  };
  ReplayOptions o;
  o.max_scans = 3;
  EXPECT_EQ(error_of(o), "replayed");
  o.initial = core::Pose2{1e6, -1e6, 0};
  EXPECT_EQ(error_of(o),
            "replay: the start pose (1000000, -1000000, 0) (--initial) is outside the map: the ray "
            "table covers x 2 .. 9 m, y -1 .. 4 m (use --global when the start is unknown)");
  o.initial = core::Pose2{2.05, 1.0, 0};  // the border wall
  EXPECT_NE(error_of(o).find("lies in cell (row 20, col 0) that the table did not cast"),
            std::string::npos)
      << error_of(o);
  o.initial = core::Pose2{1e9, 0, 0};
  EXPECT_NE(error_of(o).find("the start pose (1000000000, 0, 0) (--initial) is outside the map"),
            std::string::npos)
      << error_of(o);
  o.initial.reset();
  logs::Log off = log;
  off.scans[0].reference = core::Pose2{-50, 0, 0};
  try {
    replay_log(off, t.view, o);
    ADD_FAILURE() << "replayed";
  } catch (const core::Error& e) {
    EXPECT_NE(std::string(e.what()).find("(the reference pose of scan 0) is outside the map"),
              std::string::npos)
        << e.what();
  }
  o.initial_sigma = {-0.1, 0.1, 0.05};
  EXPECT_NE(error_of(o).find("replay: --initial-sigma x: -0.1 m is outside"), std::string::npos);
  o.initial_sigma = {0.1, 0.1, std::nan("")};
  EXPECT_NE(error_of(o).find("--initial-sigma theta"), std::string::npos) << error_of(o);
  o.initial_sigma = {0.1, 0.1, 0.05};
  o.odometry = OdometrySource::Reference;
  o.odometry_noise.alpha1 = -0.02;
  EXPECT_EQ(error_of(o),
            "replay: --odometry-noise alpha1: -0.02 is outside the plausible motion noise "
            "coefficient range 0 .. 10");
  o.odometry_noise.alpha1 = 0.02;
  EXPECT_EQ(error_of(o), "replayed");
}

// calibrate-sensor on scans simulated with 3 cm noise and 10 % random readings.
TEST(Replay, CalibratesTheSensorModel) {
  const SyntheticGrid g = small_room();
  const InMemoryTable t(g, 360, 12.0, 0.001);
  logs::Log log = drive_log(g);
  mcl::Rng rng(5);
  for (auto& s : log.scans) {
    s.ranges = mcl::testing::simulate_scan(g, *s.reference, {}, 360, s.angle_min_rad,
                                           s.angle_increment_rad, 12.0, 0.03, rng);
    for (auto& r : s.ranges)
      if (rng.uniform() < 0.1) r = float(rng.uniform(0.0, 12.0));
  }
  mcl::SensorConfig start;
  const auto res = calibrate_sensor(log, t.view, start);
  EXPECT_GT(res.readings, 10000u);
  // The table's ranges start at cell centres (up to 7 cm from the true sensor at 10 cm), so the
  // learnt sigma_hit is the sensor noise plus that quantisation.
  EXPECT_GT(res.sensor.sigma_hit_m, 0.03);
  EXPECT_LT(res.sensor.sigma_hit_m, 0.1);
  EXPECT_NEAR(res.sensor.z_rand, 0.1, 0.04);
  EXPECT_GT(res.sensor.z_hit, 0.8);
  EXPECT_EQ(res.sensor.z_max, 0.0);
}

}  // namespace
}  // namespace floorcast::replay

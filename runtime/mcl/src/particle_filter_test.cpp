#include "floorcast/mcl/particle_filter.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <numbers>

#include "filter_fixture.hpp"
#include "floorcast/mcl/beam_sensor_model.hpp"

namespace floorcast::mcl {
namespace {

using testing::room_drive;
using testing::room_world;
using testing::simulate_scan;

constexpr double kDeg = std::numbers::pi / 180;

struct RunResult {
  double pos_err = 0, heading_err = 0;
  std::vector<core::Pose2> estimates;
};

// Drives the room with odometry = truth increments perturbed by the motion model (alpha 0.01),
// 360-beam scans with 2 cm noise, and returns the final error.
RunResult drive(ParticleFilter& f, const std::vector<core::Pose2>& truth,
                const core::Pose2& mount = {}, std::uint64_t seed = 99, std::size_t kidnap_at = 0,
                std::size_t kidnap_skip = 0) {
  const auto& w = room_world();
  Rng rng(seed);
  MotionConfig mc;
  mc.alpha1 = mc.alpha2 = mc.alpha3 = mc.alpha4 = 0.01;
  const MotionModel noise(mc);
  core::Pose2 odom{5, 5, 1};  // odometry frame unrelated to the map
  RunResult r;
  std::vector<core::Pose2> path = truth;
  if (kidnap_at > 0) {
    // At kidnap_at the robot is carried kidnap_skip poses ahead along its route (odometry sees
    // nothing) and drives on from there.
    path.resize(truth.size() - kidnap_skip);
    for (std::size_t i = kidnap_at; i < path.size(); ++i) path[i] = truth[i + kidnap_skip];
  }
  for (std::size_t i = 0; i < path.size(); ++i) {
    if (i > 0) {
      const core::Pose2 d = (i == kidnap_at) ? core::Pose2{} : path[i - 1].between(path[i]);
      const core::Pose2 prev = odom;
      const core::Pose2 ideal = odom.compose(d);
      const auto u = OdometryDelta::between(prev, ideal, 0.01);
      odom = noise.sample(prev, u, noise.noise_for(u), rng);
    }
    const auto ranges = simulate_scan(w.grid, path[i], mount, 360, 0.0, kDeg, 12.0, 0.02, rng);
    f.update(odom, ScanView{0.0, kDeg, ranges});
    r.estimates.push_back(f.estimate().pose);
    if (std::getenv("FLOORCAST_DEBUG_DRIVE"))
      std::printf("%zu err %.2f lost %.2f inj %d n %d neff %.0f\n", i,
                  std::hypot(f.estimate().pose.x - path[i].x, f.estimate().pose.y - path[i].y),
                  f.estimate().lost, f.injected_last_resample(), f.size(), f.estimate().n_eff);
  }
  const core::Pose2 e = f.estimate().pose;
  r.pos_err = std::hypot(e.x - path.back().x, e.y - path.back().y);
  r.heading_err = std::abs(core::angle_diff(e.theta, path.back().theta));
  return r;
}

MclConfig base_config() {
  MclConfig c;
  c.gating.min_distance_m = 0.0;
  c.gating.min_angle_rad = 0.0;
  c.motion.alpha1 = c.motion.alpha2 = c.motion.alpha3 = c.motion.alpha4 = 0.02;
  return c;
}

void init_near(ParticleFilter& f, const core::Pose2& truth) {
  f.init_gaussian({truth.x + 0.3, truth.y - 0.2, truth.theta + 0.1},
                  Eigen::Vector3d(0.3 * 0.3, 0.3 * 0.3, 0.2 * 0.2).asDiagonal());
}

TEST(ParticleFilter, TracksFromAnInitialPoseWithCovariance) {
  const auto truth = room_drive();
  ParticleFilter f(base_config(), room_world().table.view);
  init_near(f, truth[0]);
  const auto r = drive(f, truth);
  EXPECT_LT(r.pos_err, 0.1);
  EXPECT_LT(r.heading_err, 3 * kDeg);
  EXPECT_EQ(f.size(), 500);
  EXPECT_LT(f.estimate().covariance(0, 0), 0.05);
}

TEST(ParticleFilter, VariantsTrack) {
  const auto truth = room_drive();
  struct Variant {
    const char* name;
    const char* set;
  };
  for (const Variant v : {Variant{"likelihood field", "sensor.model=likelihood_field"},
                          Variant{"multinomial", "resampling.method=multinomial"},
                          Variant{"triangular", "motion.noise=triangular"},
                          Variant{"max readings", "sensor.use_max_readings=true"}}) {
    MclConfig c = base_config();
    apply_config_override(c, v.set);
    if (c.sensor.use_max_readings) {
      c.sensor.z_max = 0.05;
      c.sensor.z_rand = 0.05;
    }
    ParticleFilter f(c, room_world().table.view);
    init_near(f, truth[0]);
    const auto r = drive(f, truth);
    EXPECT_LT(r.pos_err, 0.15) << v.name;
    EXPECT_LT(r.heading_err, 4 * kDeg) << v.name;
  }
}

TEST(ParticleFilter, TracksOnAByteTable) {
  const auto& w = room_world();
  const testing::InMemoryTable t8(w.grid, 360, 12.0, 0.1, true);  // uint8, scale = cell size
  const auto truth = room_drive();
  ParticleFilter f(base_config(), t8.view);
  init_near(f, truth[0]);
  const auto r = drive(f, truth);
  EXPECT_LT(r.pos_err, 0.15);
  EXPECT_LT(r.heading_err, 4 * kDeg);
}

TEST(ParticleFilter, AppliesTheMountingOffset) {
  const auto truth = room_drive();
  const core::Pose2 mount{0.25, 0.1, 0.5};
  MclConfig c = base_config();
  c.sensor.mount_x_m = mount.x;
  c.sensor.mount_y_m = mount.y;
  c.sensor.mount_yaw_rad = mount.theta;
  ParticleFilter f(c, room_world().table.view);
  init_near(f, truth[0]);
  const auto r = drive(f, truth, mount);
  EXPECT_LT(r.pos_err, 0.1);
  EXPECT_LT(r.heading_err, 3 * kDeg);
  // Without the offset configured the estimate is clearly off: the filter absorbs part of the
  // 29-degree mounting yaw (12.9 degrees of final heading error on this table, whose diagonal
  // bins come from casters::GridDdaCaster's corner rule), far beyond the 3 degrees above.
  ParticleFilter g(base_config(), room_world().table.view);
  init_near(g, truth[0]);
  const auto r2 = drive(g, truth, mount);
  EXPECT_GT(r2.heading_err, 10 * kDeg);
}

TEST(ParticleFilter, GlobalLocalizationConverges) {
  const auto truth = room_drive();
  MclConfig c = base_config();
  c.particles.count = 5000;
  ParticleFilter f(c, room_world().table.view);
  f.init_global();
  EXPECT_TRUE(f.global_mode());
  const auto r = drive(f, truth);
  EXPECT_LT(r.pos_err, 0.15);
  EXPECT_LT(r.heading_err, 4 * kDeg);
  EXPECT_EQ(f.estimate().clusters, 1);
  EXPECT_FALSE(f.global_mode());  // converged: back to the tracking model
}

// A featureless rectangle looks the same after a half turn about its centre: the filter must
// keep both hypotheses, and the best-cluster estimate picks one of them (not their mean).
TEST(ParticleFilter, SymmetricMapKeepsTwoModes) {
  testing::SyntheticGrid g(60, 100, 0.1);
  g.border();
  const testing::InMemoryTable t(g, 360, 12.0);
  MclConfig c = base_config();
  c.particles.count = 4000;
  c.recovery.inject = false;
  ParticleFilter f(c, t.view);
  Rng rng(3);
  const core::Pose2 truth{3.0, 2.0, 0.3};
  const core::Pose2 mirror{10.0 - 3.0, 6.0 - 2.0, core::wrap_angle(0.3 + std::numbers::pi)};
  // The cloud after global localization's first updates: two blobs, one per hypothesis (a
  // uniform start decides between them by the luck of the draw).
  std::vector<core::Pose2> start;
  for (int i = 0; i < 4000; ++i) {
    const core::Pose2& m = i % 2 ? mirror : truth;
    start.push_back(
        {m.x + 0.1 * rng.normal(), m.y + 0.1 * rng.normal(), m.theta + 0.05 * rng.normal()});
  }
  f.set_particles(start);
  // Turning in place (so the motion noise keeps the cloud diverse); the mirror turns alike.
  core::Pose2 truth_now = truth;
  for (int i = 0; i < 10; ++i) {
    truth_now.theta = core::wrap_angle(truth.theta + 0.1 * i);
    const auto ranges = simulate_scan(g, truth_now, {}, 360, 0.0, kDeg, 12.0, 0.02, rng);
    f.update(core::Pose2{0, 0, truth_now.theta}, ScanView{0.0, kDeg, ranges});
  }
  const core::Pose2 mirror_now{mirror.x, mirror.y,
                               core::wrap_angle(truth_now.theta + std::numbers::pi)};
  const auto& e = f.estimate();
  EXPECT_GE(e.clusters, 2);
  EXPECT_LT(e.best_cluster_weight, 0.85);
  int near_truth = 0, near_mirror = 0;
  for (int i = 0; i < f.size(); ++i) {
    const core::Pose2 p = f.particle(i);
    if (std::hypot(p.x - truth.x, p.y - truth.y) < 0.3 &&
        std::abs(core::angle_diff(p.theta, truth_now.theta)) < 0.2)
      ++near_truth;
    if (std::hypot(p.x - mirror.x, p.y - mirror.y) < 0.3 &&
        std::abs(core::angle_diff(p.theta, mirror_now.theta)) < 0.2)
      ++near_mirror;
  }
  EXPECT_GT(near_truth, f.size() / 10);
  EXPECT_GT(near_mirror, f.size() / 10);
  const bool picks_one = std::hypot(e.pose.x - truth.x, e.pose.y - truth.y) < 0.3 ||
                         std::hypot(e.pose.x - mirror.x, e.pose.y - mirror.y) < 0.3;
  EXPECT_TRUE(picks_one) << e.pose.x << "," << e.pose.y << "," << e.pose.theta << " truth "
                         << truth_now.theta;
  // The mean of all particles sits between the modes, which is why the cluster is reported.
  EXPECT_LT(std::hypot(e.mean.x - 5.0, e.mean.y - 3.0), 1.5);
}

TEST(ParticleFilter, RecoversFromAKidnapping) {
  const auto truth = room_drive({-1.0, -2.0}, 2);
  MclConfig c = base_config();
  c.particles.count = 2000;
  c.recovery.inject = true;  // augmented MCL's injection is what finds the robot (off by default)
  ParticleFilter f(c, room_world().table.view);
  init_near(f, truth[0]);
  // Two laps; carried a quarter lap ahead (round a corner: another wall, another heading)
  // after a third of the first lap.
  const std::size_t lap = truth.size() / 2;
  const auto r = drive(f, truth, {}, 5, lap / 3, lap / 4);
  EXPECT_GT(std::hypot(truth[lap / 3].x - truth[lap / 3 + lap / 4].x,
                       truth[lap / 3].y - truth[lap / 3 + lap / 4].y),
            2.0);
  EXPECT_LT(r.pos_err, 0.15);
  EXPECT_LT(r.heading_err, 5 * kDeg);
}

TEST(ParticleFilter, LostRisesWhenTheScansStopFitting) {
  const auto truth = room_drive();
  MclConfig c = base_config();
  ParticleFilter f(c, room_world().table.view);
  init_near(f, truth[0]);
  drive(f, truth);
  EXPECT_LT(f.estimate().lost, 0.2);
  // Scans from elsewhere: the short-term average drops below the long-term one.
  Rng rng(1);
  const core::Pose2 elsewhere{-1.0 + 6.0, -2.0 + 4.0, 2.0};
  core::Pose2 odom{0, 0, 0};
  double peak = 0;
  for (int i = 0; i < 40; ++i) {
    const auto ranges =
        simulate_scan(room_world().grid, elsewhere, {}, 360, 0.0, kDeg, 12.0, 0.02, rng);
    f.correct(ScanView{0.0, kDeg, ranges});
    f.compute_estimate();
    peak = std::max(peak, f.estimate().lost);
    (void)odom;
  }
  EXPECT_GT(peak, 0.5);
}

TEST(ParticleFilter, SameSeedSameTrajectoryBitForBit) {
  const auto truth = room_drive();
  auto run = [&](std::uint64_t seed) {
    MclConfig c = base_config();
    c.seed = seed;
    c.particles.kld = true;
    c.particles.min_count = 200;
    c.particles.max_count = 3000;
    ParticleFilter f(c, room_world().table.view);
    f.init_global();
    return drive(f, truth).estimates;
  };
  const auto a = run(17), b = run(17), d = run(18);
  ASSERT_EQ(a.size(), b.size());
  bool differs = false;
  for (std::size_t i = 0; i < a.size(); ++i) {
    EXPECT_EQ(a[i].x, b[i].x);
    EXPECT_EQ(a[i].y, b[i].y);
    EXPECT_EQ(a[i].theta, b[i].theta);
    differs |= a[i].x != d[i].x;
  }
  EXPECT_TRUE(differs);
}

TEST(ParticleFilter, KldShrinksTheCloudOnceConverged) {
  const auto truth = room_drive();
  MclConfig c = base_config();
  c.particles.kld = true;
  c.particles.count = 200;
  c.particles.min_count = 200;
  c.particles.max_count = 8000;
  ParticleFilter f(c, room_world().table.view);
  f.init_global();
  EXPECT_EQ(f.size(), 8000);
  const auto r = drive(f, truth);
  EXPECT_LT(r.pos_err, 0.15);
  EXPECT_LT(f.size(), 1000);
  EXPECT_GE(f.size(), 200);
}

TEST(ParticleFilter, GatesSmallMotionAndPropagatesTheEstimate) {
  MclConfig c;  // default gate: 5 cm, 5 degrees
  ParticleFilter f(c, room_world().table.view);
  const core::Pose2 truth{2.0, 1.0, 0.0};
  f.init_gaussian(truth, Eigen::Vector3d(0.01, 0.01, 0.001).asDiagonal());
  Rng rng(2);
  const auto ranges = simulate_scan(room_world().grid, truth, {}, 360, 0.0, kDeg, 12.0, 0.0, rng);
  EXPECT_TRUE(f.update({0, 0, 0}, ScanView{0.0, kDeg, ranges}));
  const core::Pose2 before = f.estimate().pose;
  EXPECT_FALSE(f.update({0.02, 0, 0.01}, ScanView{0.0, kDeg, ranges}));
  EXPECT_FALSE(f.estimate().updated);
  EXPECT_NEAR(f.estimate().pose.x, before.compose({0.02, 0, 0.01}).x, 1e-12);
  EXPECT_FALSE(f.update({0.04, 0, 0.0}, ScanView{0.0, kDeg, ranges}));
  EXPECT_NEAR(f.estimate().pose.x, before.compose({0.04, 0, 0}).x, 1e-12);  // not accumulated twice
  EXPECT_TRUE(f.update({0.06, 0, 0}, ScanView{0.0, kDeg, ranges}));
}

// The gate measures rotation as the motion model decomposes it (|rot1| + |rot2|): 3 cm sideways
// with no net turn is rot1 = 90 degrees, rot2 = -90 degrees, an increment the model perturbs by
// alpha1 (pi/2)^2 each, so it must not be skipped as "no motion".
TEST(ParticleFilter, GateCountsTheDecomposedRotationOfASidewaysStep) {
  MclConfig c;  // default gate: 5 cm, 5 degrees; rot1 defined from 1 cm on
  ParticleFilter f(c, room_world().table.view);
  const core::Pose2 truth{2.0, 1.0, 0.0};
  f.init_gaussian(truth, Eigen::Vector3d(0.01, 0.01, 0.001).asDiagonal());
  Rng rng(2);
  const auto ranges = simulate_scan(room_world().grid, truth, {}, 360, 0.0, kDeg, 12.0, 0.0, rng);
  EXPECT_TRUE(f.update({0, 0, 0}, ScanView{0.0, kDeg, ranges}));
  EXPECT_FALSE(f.update({0.005, 0.005, 0.0}, ScanView{0.0, kDeg, ranges}));  // < 1 cm: rot1 = 0
  EXPECT_TRUE(f.update({0.0, 0.03, 0.0}, ScanView{0.0, kDeg, ranges}));
  EXPECT_TRUE(f.estimate().updated);
}

// The fast path (table lookups, bins, mounting offset) against the slow formula: for each
// selected beam, z* from the table at the sensor's cell and nearest bin, log beam_density summed.
TEST(ParticleFilter, FastLikelihoodMatchesTheFormulas) {
  const auto& w = room_world();
  MclConfig c;
  c.sensor.mount_x_m = 0.1;
  c.sensor.mount_yaw_rad = 0.2;
  // A table whose range scale is the lattice step (1 cm, shift 0): no quantisation differences.
  const testing::InMemoryTable t(w.grid, 360, 12.0, 0.01);
  ParticleFilter f(c, t.view);
  f.init_gaussian({3, 1, 0}, Eigen::Matrix3d::Identity() * 0.01);
  Rng rng(8);
  std::vector<float> ranges =
      simulate_scan(w.grid, {3, 1, 0}, {0.1, 0, 0.2}, 360, 0.0, kDeg, 12.0, 0.05, rng);
  for (auto& r : ranges) r = float(std::round(double(r) * 100) / 100);  // on the 1 cm lattice
  f.correct(ScanView{0.0, kDeg, ranges});
  ASSERT_EQ(dynamic_cast<const BeamSensorModel&>(f.sensor_model()).likelihood_table().shift(), 0);
  const auto& beams = f.selected_beams();
  ASSERT_EQ(beams.count, 36);
  for (const core::Pose2 p :
       {core::Pose2{3, 1, 0}, core::Pose2{2.5, 0.5, 1.0}, core::Pose2{1.5, 4.0, -2.5}}) {
    const core::Pose2 laser = p.compose({0.1, 0, 0});
    const auto cell = t.view.geometry().cell_of(laser.position());
    const std::size_t lin = t.view.geometry().linear(cell);
    double slow = 0;
    for (int j = 0; j < beams.count; ++j) {
      const int k = t.view.angles().nearest(p.theta + beams.bearing_rad[std::size_t(j)]);
      slow += std::log(
          beam_density(beams.range_m[std::size_t(j)], t.view.range_m(lin, k), f.config().sensor));
    }
    EXPECT_NEAR(f.measurement_log_likelihood(p), slow, 1e-3 * beams.count) << p.x << "," << p.y;
  }
}

TEST(ParticleFilter, RefusesBadInput) {
  MclConfig c;
  c.sensor.z_hit = 0.5;
  EXPECT_THROW(ParticleFilter(c, room_world().table.view), core::Error);
  ParticleFilter f(MclConfig{}, room_world().table.view);
  std::vector<float> r(360, 1.0f);
  EXPECT_THROW(f.update({}, ScanView{0, kDeg, r}), core::Error);  // not initialised
  EXPECT_THROW(f.init_gaussian({}, -Eigen::Matrix3d::Identity()), core::Error);
  testing::SyntheticGrid full(4, 4, 0.1);
  for (auto& o : full.occupied) o = 1;
  const testing::InMemoryTable t(full, 8, 1.0);
  EXPECT_THROW(ParticleFilter(MclConfig{}, t.view), core::Error);
}

}  // namespace
}  // namespace floorcast::mcl

namespace floorcast::mcl {
namespace {

// resampling.interval = 3: resampling is considered only on every third sensor update (with
// neff_fraction = 1 it then always happens: the weights become uniform exactly then).
TEST(ParticleFilter, ResamplesOnlyEveryIntervalUpdates) {
  MclConfig c = base_config();
  c.resampling.interval = 3;
  c.resampling.neff_fraction = 1.0;
  ParticleFilter f(c, room_world().table.view);
  const auto truth = room_drive();
  init_near(f, truth[0]);
  Rng rng(4);
  for (int i = 0; i < 9; ++i) {
    const auto ranges = simulate_scan(room_world().grid, truth[std::size_t(i)], {}, 360, 0.0, kDeg,
                                      12.0, 0.02, rng);
    f.update(truth[std::size_t(i)], ScanView{0.0, kDeg, ranges});
    const bool uniform = f.estimate().n_eff > 0 && std::abs(f.weight(0) - 1.0 / f.size()) < 1e-15 &&
                         std::abs(f.weight(f.size() - 1) - 1.0 / f.size()) < 1e-15;
    EXPECT_EQ(uniform, (i + 1) % 3 == 0) << "update " << i + 1;
  }
}

TEST(ParticleFilter, InjectFalseKeepsTheHealthValueButInjectsNothing) {
  MclConfig c = base_config();
  c.recovery.inject = false;
  ParticleFilter f(c, room_world().table.view);
  const auto truth = room_drive();
  init_near(f, truth[0]);
  drive(f, truth);
  Rng rng(1);
  double peak = 0;
  for (int i = 0; i < 40; ++i) {
    const auto ranges =
        simulate_scan(room_world().grid, {5.0, 2.0, 2.0}, {}, 360, 0.0, kDeg, 12.0, 0.02, rng);
    f.correct(ScanView{0.0, kDeg, ranges});
    f.compute_estimate();
    f.resample();
    peak = std::max(peak, f.estimate().lost);
    EXPECT_EQ(f.injected_last_resample(), 0);
  }
  EXPECT_GT(peak, 0.5);
}

}  // namespace
}  // namespace floorcast::mcl

// The Intel Research Lab log (../shared/datasets/logs/intel-corrected.log.gz, when present):
// its map rendered from its own scans at the reference poses (map-tools from-log's renderer),
// a ray table cast from that map by the exact test caster, and the log replayed with odometry
// rebuilt from the reference increments plus Thrun noise (alpha 0.02, 0.002, 0.01, 0.001, the
// setting of the MRPT figures in the dataset README).
//
// CI runs a shortened version on a 10 cm map. FLOORCAST_INTEL_FULL=1 runs the whole log on a
// 5 cm map and prints the figures recorded in docs/performance.md.
#include <gtest/gtest.h>

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <numbers>

#include "floorcast/logs/render.hpp"
#include "floorcast/mcl_testing/test_table.hpp"
#include "floorcast/replay/replay.hpp"
#include "floorcast/testing/testing.hpp"

namespace floorcast::replay {
namespace {

constexpr double kDeg = std::numbers::pi / 180;

struct IntelWorld {
  logs::Log log;
  std::unique_ptr<mcl::testing::SyntheticGrid> grid;
  std::unique_ptr<mcl::testing::InMemoryTable> table;
  double render_s = 0, cast_s = 0;
};

std::unique_ptr<IntelWorld> load_intel(const std::filesystem::path& path, double res) {
  auto w = std::make_unique<IntelWorld>();
  w->log = logs::read_log_file(path);
  const auto t0 = std::chrono::steady_clock::now();
  logs::RenderOptions ro;
  ro.resolution_m = res;
  const logs::RenderedGrid r = logs::render_scans(w->log, ro);
  const auto t1 = std::chrono::steady_clock::now();
  w->grid = std::make_unique<mcl::testing::SyntheticGrid>(r.geometry.rows(), r.geometry.cols(), res,
                                                          r.geometry.origin_m());
  std::vector<std::uint8_t> free(r.cells.size());
  for (std::size_t i = 0; i < r.cells.size(); ++i) {
    w->grid->occupied[i] = artifacts::Cell(r.cells[i]) == artifacts::Cell::Occupied;
    free[i] = artifacts::Cell(r.cells[i]) == artifacts::Cell::Free;
  }
  w->table = std::make_unique<mcl::testing::InMemoryTable>(*w->grid, 360, 30.0, 0.01, false, &free);
  const auto t2 = std::chrono::steady_clock::now();
  w->render_s = std::chrono::duration<double>(t1 - t0).count();
  w->cast_s = std::chrono::duration<double>(t2 - t1).count();
  return w;
}

ReplayOptions intel_options() {
  ReplayOptions o;
  o.odometry = OdometrySource::Reference;
  o.odometry_noise.alpha1 = 0.02;
  o.odometry_noise.alpha2 = 0.002;
  o.odometry_noise.alpha3 = 0.01;
  o.odometry_noise.alpha4 = 0.001;
  o.config.sensor.max_range_m = 30.0;
  o.config.motion.alpha1 = 0.05;
  o.config.motion.alpha2 = 0.005;
  o.config.motion.alpha3 = 0.03;
  o.config.motion.alpha4 = 0.003;
  // As runtime/config/intel.yaml: the LIDAR poses of turns on the spot step a few cm sideways,
  // and the log is already thinned (gating would only skip scans whose synthetic odometry
  // fakes standing still): docs/performance.md#mcl.
  o.config.motion.uncertain_short_direction = true;
  o.config.gating.min_distance_m = 0.0;
  o.config.gating.min_angle_rad = 0.0;
  o.initial_sigma = {0.1, 0.1, 3 * kDeg};
  // Tracking: no injection. On this log w_fast / w_slow sits at 0.3..0.5 while the pose is
  // right (the scans fit some places of the rendered map worse than others), and injecting at
  // that rate costs accuracy; the lost value is still computed.
  o.config.recovery.inject = false;
  return o;
}

void print(const char* what, const logs::EvalResult& e, const ReplayResult& r) {
  std::printf(
      "%s: scans %zu, converged %s after %zu scans, position RMSE %.1f cm, heading RMSE %.2f deg, "
      "max %.1f cm / %.2f deg, lost %.1f s, %.1f us per update\n",
      what, e.rows, e.converged ? "yes" : "no", e.rows_to_converge, e.position_rmse_m * 100,
      e.heading_rmse_rad / kDeg, e.max_position_error_m * 100, e.max_heading_error_rad / kDeg,
      core::to_seconds(e.time_lost), r.mean_update_us);
}

TEST(Intel, TracksAndLocalizesGlobally) {
  FLOORCAST_DATASET_OR_SKIP(path, "logs/intel-corrected.log.gz");
  const bool full = std::getenv("FLOORCAST_INTEL_FULL") != nullptr;
  const auto w = load_intel(path, full ? 0.05 : 0.1);
  std::printf("map %d x %d at %.2f m: render %.2f s, cast %.2f s\n", w->grid->geometry.rows(),
              w->grid->geometry.cols(), w->grid->geometry.resolution_m(), w->render_s, w->cast_s);
  const auto ref = reference_track(w->log);

  // Tracking from the first reference pose.
  ReplayOptions o = intel_options();
  o.max_scans = full ? 0 : 150;
  const auto r = replay_log(w->log, w->table->view, o);
  const auto e = logs::evaluate_track(r.track, ref);
  print("tracking", e, r);
  EXPECT_TRUE(e.converged);
  EXPECT_LE(e.position_rmse_m, full ? 0.10 : 0.12);
  // The target (full log: 0.75 degrees, docs/performance.md#mcl).
  EXPECT_LE(e.heading_rmse_rad, 2.0 * kDeg);
  EXPECT_EQ(e.rows_lost, 0u);
  if (full) {
    ReplayOptions lo = intel_options();
    lo.odometry = OdometrySource::Log;
    const auto rl = replay_log(w->log, w->table->view, lo);
    const auto el = logs::evaluate_track(rl.track, ref);
    print("tracking, log odometry", el, rl);
    EXPECT_LE(el.position_rmse_m, 0.10);
    EXPECT_LE(el.heading_rmse_rad, 2 * kDeg);
  }

  // Global localization: uniform start, KLD from 50000 particles down (the smoother global
  // model until converged, then the tracking model: docs/mcl.md).
  ReplayOptions g = intel_options();
  g.global = true;
  g.config.particles.kld = true;
  g.config.particles.count = 500;
  g.config.particles.min_count = 500;
  g.config.particles.max_count = 50000;
  g.max_scans = full ? 0 : 40;
  const auto rg = replay_log(w->log, w->table->view, g);
  const auto eg = logs::evaluate_track(rg.track, ref);
  print("global", eg, rg);
  EXPECT_TRUE(eg.converged);
  EXPECT_LE(eg.rows_to_converge, 30u);
}

}  // namespace
}  // namespace floorcast::replay

// BM_MclUpdate/particles/beams: one full update (motion + beam model + estimate + resampling,
// which is forced every update: neff_fraction = 1) on one thread.
// Scenario: a 10 m x 8 m room at 5 cm (200 x 160 cells), 360 angle bins, uint16 at 1 mm
// (23 MB table), 360-reading scans at 2 cm noise; the cloud starts as N(truth, 0.2 m, 0.1 rad)
// and follows a drive round the room.
#include <benchmark/benchmark.h>

#include <numbers>

#include "filter_fixture.hpp"
#include "floorcast/mcl/cluster_estimate.hpp"

namespace floorcast::mcl {
namespace {

struct BenchWorld {
  testing::SyntheticGrid grid = testing::room_grid(0.05);
  testing::InMemoryTable table{grid, 360, 12.0};
  std::vector<core::Pose2> path = testing::room_drive({-1.0, -2.0}, 1);
  std::vector<std::vector<float>> scans;
  BenchWorld() {
    Rng rng(1);
    for (const auto& p : path)
      scans.push_back(
          testing::simulate_scan(grid, p, {}, 360, 0.0, std::numbers::pi / 180, 12.0, 0.02, rng));
  }
};

const BenchWorld& world() {
  static const BenchWorld* w = new BenchWorld();
  return *w;
}

void run(benchmark::State& state, const char* model) {
  const auto& w = world();
  MclConfig c;
  c.particles.count = int(state.range(0));
  c.sensor.beams = int(state.range(1));
  apply_config_override(c, std::string("sensor.model=") + model);
  c.gating.min_distance_m = 0;
  c.gating.min_angle_rad = 0;
  c.resampling.neff_fraction = 1.0;
  c.recovery.inject = false;
  ParticleFilter f(c, w.table.view);
  f.init_gaussian(w.path[0], Eigen::Vector3d(0.04, 0.04, 0.01).asDiagonal());
  std::size_t i = 0;
  for (auto _ : state) {
    f.update(w.path[i], ScanView{0.0, std::numbers::pi / 180, w.scans[i]});
    benchmark::DoNotOptimize(f.estimate());
    if (++i == w.path.size()) i = 0;
  }
  state.counters["particles"] = f.size();
}

void BM_MclUpdate(benchmark::State& state) { run(state, "beam"); }
void BM_MclUpdateLikelihoodField(benchmark::State& state) { run(state, "likelihood_field"); }

BENCHMARK(BM_MclUpdate)
    ->Args({500, 36})
    ->Args({10000, 360})
    ->Unit(benchmark::kMicrosecond)
    ->Repetitions(5)
    ->ReportAggregatesOnly(true);
BENCHMARK(BM_MclUpdateLikelihoodField)
    ->Args({500, 36})
    ->Args({10000, 360})
    ->Unit(benchmark::kMicrosecond)
    ->Repetitions(5)
    ->ReportAggregatesOnly(true);

// BM_ClusterEstimate/particles/spread: the estimate alone (bins, clusters, means, covariances).
// spread 0: a tracking cloud, N((3, 2, 1 rad), 0.1 m, 3 degrees); spread 1: a global one,
// uniform over 40 m x 40 m and all headings.
void BM_ClusterEstimate(benchmark::State& state) {
  const int n = int(state.range(0));
  ParticleSet p(n);
  p.resize(n);
  Rng rng(3);
  for (int i = 0; i < n; ++i) {
    if (state.range(1) == 0)
      p.set_pose(i, {3 + 0.1 * rng.normal(), 2 + 0.1 * rng.normal(), 1 + 0.05 * rng.normal()});
    else
      p.set_pose(i, {rng.uniform(0, 40), rng.uniform(0, 40),
                     rng.uniform(-std::numbers::pi, std::numbers::pi)});
    p.weight(i) = 1.0 / n;
  }
  ClusterEstimator est(EstimateConfig{}, n);
  for (auto _ : state) benchmark::DoNotOptimize(est.estimate(p));
}

BENCHMARK(BM_ClusterEstimate)
    ->Args({500, 0})
    ->Args({10000, 1})
    ->Unit(benchmark::kMicrosecond)
    ->Repetitions(5)
    ->ReportAggregatesOnly(true);

}  // namespace
}  // namespace floorcast::mcl

BENCHMARK_MAIN();

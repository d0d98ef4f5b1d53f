// Compact against dense ray tables under the filter (issue 13, docs/performance.md "Compact ray
// tables"): one campus module's table in both layouts ($FLOORCAST_BENCH_DENSE and
// $FLOORCAST_BENCH_COMPACT: floors directories holding NN/rays.h5, module $FLOORCAST_BENCH_MODULE,
// default 03), page cache warm.
// - Converged: one update of 500 particles x 36 beams around a free cell, robot still.
// - Global: one update of 10 000 particles spread over the free cells, after a first update
//   (which decompresses every tile the cloud touches: all of them).
// - Switch: ModuleTables::switch_to of a module prepared (opened in the background, as on the
//   robot) plus the first converged update (which decompresses the tiles the cloud touches);
//   Open: the open itself (attributes, mask, the compact table's tile index).
// Skipped with a message when the tables are absent.
#include <benchmark/benchmark.h>

#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <memory>
#include <numbers>
#include <optional>
#include <thread>
#include <vector>

#include "floorcast/artifacts/ray_table.hpp"
#include "floorcast/mcl/particle_filter.hpp"
#include "floorcast/robot/module_tables.hpp"

namespace fc = floorcast;
namespace {

int module_id() {
  const char* m = std::getenv("FLOORCAST_BENCH_MODULE");
  return m ? std::atoi(m) : 3;
}

std::optional<std::filesystem::path> floors(const char* var) {
  const char* d = std::getenv(var);
  if (!d) return std::nullopt;
  char nn[8];
  std::snprintf(nn, sizeof nn, "%02d", module_id());
  const auto p = std::filesystem::path(d) / nn / "rays.h5";
  if (!std::filesystem::exists(p)) return std::nullopt;
  return std::filesystem::path(d);
}

std::filesystem::path rays(const std::filesystem::path& dir) {
  return fc::robot::ModuleTables::floors_layout(dir)(module_id());
}

// A free cell well inside the map and the scan seen from it (the dense table's ranges).
struct Truth {
  fc::core::Pose2 pose;
  std::vector<float> scan;
};
Truth truth_of(const fc::artifacts::RayTableView& v) {
  const auto& g = v.geometry();
  Truth t;
  for (int r = g.rows() / 2; r < g.rows(); ++r) {
    const std::size_t cell = std::size_t(r) * std::size_t(g.cols()) + std::size_t(g.cols() / 2);
    if (v.was_cast(cell)) {
      const auto c = g.cell_center(g.cell_at(cell));
      t.pose = {c.x, c.y, 0.3};
      break;
    }
  }
  for (int i = 0; i < 360; ++i)
    t.scan.push_back(
        float(v.range_m({t.pose.x, t.pose.y}, t.pose.theta + i * std::numbers::pi / 180)));
  return t;
}

fc::mcl::MclConfig config(int particles) {
  fc::mcl::MclConfig c;
  c.particles.count = particles;
  c.sensor.beams = 36;
  c.gating.min_distance_m = 0;
  c.gating.min_angle_rad = 0;
  c.resampling.neff_fraction = 1.0;
  c.recovery.inject = false;
  return c;
}

void converged(benchmark::State& state, const char* var) {
  const auto dir = floors(var);
  if (!dir) return state.SkipWithError("set FLOORCAST_BENCH_DENSE / _COMPACT to floors dirs");
  const auto table = fc::artifacts::RayTable::open(rays(*dir));
  const Truth t = truth_of(table.view());
  fc::mcl::ParticleFilter f(config(500), table.view());
  f.init_gaussian(t.pose, Eigen::Vector3d(0.04, 0.04, 0.01).asDiagonal());
  for (auto _ : state) {
    f.update(t.pose, fc::mcl::ScanView{0.0, std::numbers::pi / 180, t.scan});
    benchmark::DoNotOptimize(f.estimate());
  }
}
void BM_ConvergedDense(benchmark::State& s) { converged(s, "FLOORCAST_BENCH_DENSE"); }
void BM_ConvergedCompact(benchmark::State& s) { converged(s, "FLOORCAST_BENCH_COMPACT"); }
BENCHMARK(BM_ConvergedDense)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_ConvergedCompact)->Unit(benchmark::kMicrosecond);

void global(benchmark::State& state, const char* var) {
  const auto dir = floors(var);
  if (!dir) return state.SkipWithError("set FLOORCAST_BENCH_DENSE / _COMPACT to floors dirs");
  const auto table = fc::artifacts::RayTable::open(rays(*dir));
  const Truth t = truth_of(table.view());
  fc::mcl::ParticleFilter f(config(10000), table.view());
  const fc::mcl::ScanView scan{0.0, std::numbers::pi / 180, t.scan};
  f.init_global();
  f.update(t.pose, scan);  // the first update: every tile decompressed
  for (auto _ : state) {
    state.PauseTiming();
    f.init_global();
    state.ResumeTiming();
    f.update(t.pose, scan);
    benchmark::DoNotOptimize(f.estimate());
  }
  if (table.tiles()) state.counters["tiles_loaded"] = double(table.tiles()->loads());
}
void BM_GlobalDense(benchmark::State& s) { global(s, "FLOORCAST_BENCH_DENSE"); }
void BM_GlobalCompact(benchmark::State& s) { global(s, "FLOORCAST_BENCH_COMPACT"); }
BENCHMARK(BM_GlobalDense)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_GlobalCompact)->Unit(benchmark::kMillisecond);

// warm: prepare is told where the robot comes in (the truth pose stands for the door), so the
// tiles round it are decompressed in the background open, not by the first update.
void switch_to(benchmark::State& state, const char* var, bool warm) {
  const auto dir = floors(var);
  if (!dir) return state.SkipWithError("set FLOORCAST_BENCH_DENSE / _COMPACT to floors dirs");
  Truth t;
  {
    const auto table = fc::artifacts::RayTable::open(rays(*dir));
    t = truth_of(table.view());
  }
  for (auto _ : state) {
    // The next module opened in the background, as on the robot (ModuleTables::prepare).
    state.PauseTiming();
    auto m = std::make_unique<fc::robot::ModuleTables>(fc::robot::ModuleTables::floors_layout(*dir),
                                                       config(500));
    m->prepare(module_id(), warm ? std::optional(fc::core::Vec2{t.pose.x, t.pose.y})
                                 : std::optional<fc::core::Vec2>());
    while (!m->ready(module_id())) std::this_thread::sleep_for(std::chrono::milliseconds(1));
    state.ResumeTiming();
    auto& map = m->switch_to(module_id());
    auto& f = map.localizer.filter();
    f.init_gaussian(t.pose, Eigen::Vector3d(0.04, 0.04, 0.01).asDiagonal());
    f.update(t.pose, fc::mcl::ScanView{0.0, std::numbers::pi / 180, t.scan});
    benchmark::DoNotOptimize(f.estimate());
    state.PauseTiming();
    state.counters["warmed"] = double(m->warmed_count());
    if (map.table.tiles()) state.counters["tiles_loaded"] = double(map.table.tiles()->loads());
    m.reset();  // the unmapping, untimed
    state.ResumeTiming();
  }
}
void BM_SwitchDense(benchmark::State& s) { switch_to(s, "FLOORCAST_BENCH_DENSE", false); }
void BM_SwitchCompact(benchmark::State& s) { switch_to(s, "FLOORCAST_BENCH_COMPACT", false); }
void BM_SwitchDenseWarm(benchmark::State& s) { switch_to(s, "FLOORCAST_BENCH_DENSE", true); }
void BM_SwitchCompactWarm(benchmark::State& s) { switch_to(s, "FLOORCAST_BENCH_COMPACT", true); }
BENCHMARK(BM_SwitchDense)->Unit(benchmark::kMillisecond)->Iterations(10);
BENCHMARK(BM_SwitchCompact)->Unit(benchmark::kMillisecond)->Iterations(10);
BENCHMARK(BM_SwitchDenseWarm)->Unit(benchmark::kMillisecond)->Iterations(10);
BENCHMARK(BM_SwitchCompactWarm)->Unit(benchmark::kMillisecond)->Iterations(10);

// The open itself (what the background prepare does): attributes, mask, and for the compact
// table the tile index.
void open_table(benchmark::State& state, const char* var) {
  const auto dir = floors(var);
  if (!dir) return state.SkipWithError("set FLOORCAST_BENCH_DENSE / _COMPACT to floors dirs");
  for (auto _ : state) benchmark::DoNotOptimize(fc::artifacts::RayTable::open(rays(*dir)));
}
void BM_OpenDense(benchmark::State& s) { open_table(s, "FLOORCAST_BENCH_DENSE"); }
void BM_OpenCompact(benchmark::State& s) { open_table(s, "FLOORCAST_BENCH_COMPACT"); }
BENCHMARK(BM_OpenDense)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_OpenCompact)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();

// raycast-gen benchmarks (docs/performance.md#raycast-gen). Scenario of the issue: a synthetic
// office floor plan of 1000 x 1000 cells at 5 cm (about half free), 360 bins, 12 m, uint16.
//   build/bench/raycast_benchmark --benchmark_filter=Table   (one configuration per line)
// Each table benchmark casts the whole table once into a slab buffer (no file); TableToFile
// adds the HDF5 write, the fsync and the rename, i.e. what `raycast-gen` does end to end.
#include <benchmark/benchmark.h>
#include <sys/resource.h>

#include <chrono>
#include <cmath>
#include <filesystem>
#include <random>

#include "floorcast/casters/casters.hpp"
#include "floorcast/casters_testing/test_maps.hpp"
#include "floorcast/raycast/cast_table.hpp"
#include "packet_strategies.hpp"

namespace fc = floorcast;
namespace rc = floorcast::raycast;
namespace rb = floorcast::raycast_bench;

namespace {

// CPU seconds of the whole process (all threads): on a shared machine, CPU / 2 is what the
// wall time would be on two idle cores; both are reported.
double cpu_seconds() {
  rusage ru{};
  getrusage(RUSAGE_SELF, &ru);
  return double(ru.ru_utime.tv_sec + ru.ru_stime.tv_sec) +
         1e-6 * double(ru.ru_utime.tv_usec + ru.ru_stime.tv_usec);
}

const fc::artifacts::OccupancyGrid& floor_map(int side) {
  static std::map<int, fc::artifacts::OccupancyGrid> maps;
  auto it = maps.find(side);
  if (it == maps.end())
    it = maps.emplace(side, floorcast::casters::testmaps::floor_plan(side, side, 0.05, 1)).first;
  return it->second;
}

// The optimisation steps of docs/performance.md, in order, then one change at a time from the
// default.
enum Variant {
  kStep0Baseline,   // straightforward: 16 angles from one cell, unit-edge quads, every cell
  kStep1FreeOnly,   // + cast only free cells
  kStep2Merged,     // + merged wall runs (one primitive per run)
  kStep3Row16,      // + packets of 16 same-angle neighbouring cells of a row
  kStep4Tile4x4,    // + packets of 4 x 4 same-angle cells (the default)
  kStep5Clearance,  // + rays start at the cell's clearance (no gain: off by default)
  kTile2x8,         // default with 2 x 8 tiles
  kTile8x2,         // default with 8 x 2 tiles
  kRobust,          // default + RTC_SCENE_FLAG_ROBUST
  kLowQuality,      // default with RTC_BUILD_QUALITY_LOW
  kMediumQuality,   // default with RTC_BUILD_QUALITY_MEDIUM
  kIncoherent,      // default with the incoherent context flag
  kAvx2,            // default with Embree restricted to AVX2 (8-wide packets emulate 16)
  kStream,          // rtcIntersect1M per row and angle
  kSingle,          // rtcIntersect1 per ray
  kDda,             // exact 2D grid traversal, no Embree
  kSweep,           // exact per-angle sweep, no Embree
};

rc::CastOptions options_for(Variant v) {
  rc::CastOptions o;
  switch (v) {
    case kStep0Baseline:
      o.packets = std::make_shared<rb::AnglesSameCell>(/*cast_blocked_cells=*/true);
      o.merge_segments = false;
      break;
    case kStep1FreeOnly:
      o.packets = std::make_shared<rb::AnglesSameCell>();
      o.merge_segments = false;
      break;
    case kStep2Merged:
      o.packets = std::make_shared<rb::AnglesSameCell>();
      break;
    case kStep3Row16:
      o.tile_rows = 1;
      break;
    case kStep4Tile4x4:
      break;
    case kStep5Clearance:
      o.packets = std::make_shared<rb::ClearanceTiles>();
      break;
    case kTile2x8:
      o.tile_rows = 2;
      break;
    case kTile8x2:
      o.tile_rows = 8;
      break;
    case kRobust:
      o.embree.robust = true;
      break;
    case kLowQuality:
      o.embree.quality = rc::BuildQuality::Low;
      break;
    case kMediumQuality:
      o.embree.quality = rc::BuildQuality::Medium;
      break;
    case kIncoherent:
      o.embree.coherent = false;
      break;
    case kAvx2:
      o.embree.device_config = "isa=avx2";
      break;
    case kStream:
      o.packets = std::make_shared<rb::Stream>();
      break;
    case kSingle:
      o.packets = std::make_shared<rb::Single>();
      break;
    case kDda:
      o.caster = rc::CasterKind::Dda;
      break;
    case kSweep:
      o.caster = rc::CasterKind::Sweep;
      break;
  }
  return o;
}

// Casts every row of the table into a slab buffer: the casting work without the file.
void BM_Table(benchmark::State& state, Variant variant) {
  const int side = int(state.range(0));
  const fc::artifacts::OccupancyGrid& grid = floor_map(side);
  rc::CastOptions o = options_for(variant);
  double seconds = 0, build = 0, cpu = 0;
  std::uint64_t rays = 0, settled = 0;
  std::size_t segments = 0, cast = 0;
  for (auto _ : state) {
    const double c0 = cpu_seconds();
    const auto t0 = std::chrono::steady_clock::now();
    rc::TableCaster caster(grid, o);
    build = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    const auto& meta = caster.meta();
    const int slab = 16;
    std::vector<std::uint16_t> buf(std::size_t(slab) * meta.geometry.cols() * meta.angles.count());
    for (int r = 0; r < meta.geometry.rows(); r += slab)
      caster.cast_rows(r, std::min(slab, meta.geometry.rows() - r), buf.data());
    benchmark::DoNotOptimize(buf.data());
    seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    cpu = cpu_seconds() - c0;
    rays = caster.rays_cast();
    settled = caster.rays_settled_exactly();
    segments = caster.segment_count();
    cast = std::size_t(std::count(caster.cast_mask().begin(), caster.cast_mask().end(), 1));
  }
  state.counters["seconds"] = seconds;
  state.counters["cpu_s"] = cpu;
  state.counters["setup_s"] = build;
  state.counters["Mrays_s"] = double(rays) / seconds / 1e6;
  state.counters["free_frac"] = double(cast) / double(grid.geometry().cell_count());
  state.counters["segments"] = double(segments);
  state.counters["fallback_frac"] = rays ? double(settled) / double(rays) : 0.0;
}

// The whole command: cast + HDF5 write + fsync + rename; peak RSS of the process after it.
void BM_TableToFile(benchmark::State& state) {
  const int side = int(state.range(0));
  const fc::artifacts::OccupancyGrid& grid = floor_map(side);
  rc::CastOptions o;
  o.encoding =
      state.range(1) ? fc::artifacts::RangeEncoding::U8 : fc::artifacts::RangeEncoding::U16;
  const auto out = std::filesystem::temp_directory_path() / "floorcast-bench-rays.h5";
  rc::CastSummary s;
  double cpu = 0;
  for (auto _ : state) {
    const double c0 = cpu_seconds();
    s = rc::cast_table(grid, o, out);
    cpu = cpu_seconds() - c0;
  }
  std::filesystem::remove(out);
  rusage ru{};
  getrusage(RUSAGE_SELF, &ru);
  state.counters["seconds"] = s.seconds;
  state.counters["cpu_s"] = cpu;
  state.counters["Mrays_s"] = double(s.rays) / s.seconds / 1e6;
  state.counters["table_MiB"] = double(s.bytes) / (1 << 20);
  state.counters["peak_rss_MiB"] = double(ru.ru_maxrss) / 1024.0;
}

// The reference caster on the same map: per-ray time on a seeded sample of the table's rays,
// and the time it would take for the whole table at that rate on both cores.
void BM_ReferenceCaster(benchmark::State& state) {
  const int side = int(state.range(0));
  const fc::artifacts::OccupancyGrid& grid = floor_map(side);
  const floorcast::casters::ReferenceGridCaster ref(grid, floorcast::casters::Border::Wall, 12.0);
  std::vector<std::pair<fc::core::Vec2, double>> rays;
  std::mt19937_64 rng(3);
  const auto& g = grid.geometry();
  std::size_t free = grid.count(fc::artifacts::Cell::Free);
  while (rays.size() < 2000) {
    const fc::core::CellIndex c{int(rng() % unsigned(g.rows())), int(rng() % unsigned(g.cols()))};
    if (grid.at(c) != fc::artifacts::Cell::Free) continue;
    rays.push_back({g.cell_center(c), double(rng() % 360) * M_PI / 180});
  }
  double sum = 0;
  for (auto _ : state)
    for (const auto& [p, th] : rays) sum += ref.range_m(p, th);
  benchmark::DoNotOptimize(sum);
  state.SetItemsProcessed(std::int64_t(state.iterations()) * std::int64_t(rays.size()));
  state.counters["us_per_ray"] =
      benchmark::Counter(double(rays.size()) * 1e-6, benchmark::Counter::kIsIterationInvariantRate |
                                                         benchmark::Counter::kInvert);
  // seconds per iteration / (rays per iteration) * (free cells * 360) / 2 cores.
  state.counters["table_s_2cores"] = benchmark::Counter(
      double(rays.size()) * 2.0 / (double(free) * 360.0),
      benchmark::Counter::kIsIterationInvariantRate | benchmark::Counter::kInvert);
}

}  // namespace

// 1000 x 1000 @ 5 cm, 360 bins, 12 m, uint16.
BENCHMARK_CAPTURE(BM_Table, step0_baseline, kStep0Baseline)
    ->Arg(1000)
    ->Iterations(1)
    ->Unit(benchmark::kSecond)
    ->UseRealTime();
BENCHMARK_CAPTURE(BM_Table, step1_free_only, kStep1FreeOnly)
    ->Arg(1000)
    ->Iterations(1)
    ->Unit(benchmark::kSecond)
    ->UseRealTime();
BENCHMARK_CAPTURE(BM_Table, step2_merged, kStep2Merged)
    ->Arg(1000)
    ->Iterations(1)
    ->Unit(benchmark::kSecond)
    ->UseRealTime();
BENCHMARK_CAPTURE(BM_Table, step3_row16, kStep3Row16)
    ->Arg(1000)
    ->Iterations(1)
    ->Unit(benchmark::kSecond)
    ->UseRealTime();
BENCHMARK_CAPTURE(BM_Table, step4_tile4x4, kStep4Tile4x4)
    ->Arg(1000)
    ->Iterations(1)
    ->Unit(benchmark::kSecond)
    ->UseRealTime();
BENCHMARK_CAPTURE(BM_Table, step5_clearance, kStep5Clearance)
    ->Arg(1000)
    ->Iterations(1)
    ->Unit(benchmark::kSecond)
    ->UseRealTime();
BENCHMARK_CAPTURE(BM_Table, tile2x8, kTile2x8)
    ->Arg(1000)
    ->Iterations(1)
    ->Unit(benchmark::kSecond)
    ->UseRealTime();
BENCHMARK_CAPTURE(BM_Table, tile8x2, kTile8x2)
    ->Arg(1000)
    ->Iterations(1)
    ->Unit(benchmark::kSecond)
    ->UseRealTime();
BENCHMARK_CAPTURE(BM_Table, robust, kRobust)
    ->Arg(1000)
    ->Iterations(1)
    ->Unit(benchmark::kSecond)
    ->UseRealTime();
BENCHMARK_CAPTURE(BM_Table, quality_low, kLowQuality)
    ->Arg(1000)
    ->Iterations(1)
    ->Unit(benchmark::kSecond)
    ->UseRealTime();
BENCHMARK_CAPTURE(BM_Table, quality_medium, kMediumQuality)
    ->Arg(1000)
    ->Iterations(1)
    ->Unit(benchmark::kSecond)
    ->UseRealTime();
BENCHMARK_CAPTURE(BM_Table, incoherent, kIncoherent)
    ->Arg(1000)
    ->Iterations(1)
    ->Unit(benchmark::kSecond)
    ->UseRealTime();
BENCHMARK_CAPTURE(BM_Table, avx2, kAvx2)
    ->Arg(1000)
    ->Iterations(1)
    ->Unit(benchmark::kSecond)
    ->UseRealTime();
BENCHMARK_CAPTURE(BM_Table, stream1M, kStream)
    ->Arg(1000)
    ->Iterations(1)
    ->Unit(benchmark::kSecond)
    ->UseRealTime();
BENCHMARK_CAPTURE(BM_Table, single, kSingle)
    ->Arg(1000)
    ->Iterations(1)
    ->Unit(benchmark::kSecond)
    ->UseRealTime();
BENCHMARK_CAPTURE(BM_Table, dda, kDda)
    ->Arg(1000)
    ->Iterations(1)
    ->Unit(benchmark::kSecond)
    ->UseRealTime();
BENCHMARK_CAPTURE(BM_Table, sweep, kSweep)
    ->Arg(1000)
    ->Iterations(1)
    ->Unit(benchmark::kSecond)
    ->UseRealTime();
BENCHMARK(BM_TableToFile)
    ->ArgNames({"side", "uint8"})
    ->ArgsProduct({{1000}, {0, 1}})
    ->Iterations(1)
    ->Unit(benchmark::kSecond)
    ->UseRealTime();
BENCHMARK(BM_ReferenceCaster)->ArgNames({"side"})->Arg(1000)->Unit(benchmark::kMillisecond);

BENCHMARK_MAIN();

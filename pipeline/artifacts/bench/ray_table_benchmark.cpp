// The cost of a table's integrity checks (docs/performance.md "Table integrity"):
// first touch of one checksum block, the full check (verify_all), and a lookup with and without
// the per-particle verified-flag test, on a 1000 x 1000 @ 5 cm, 360-bin uint16 table (687 MiB),
// page cache warm. The table is written to the temp directory and removed at exit.
#include <benchmark/benchmark.h>

#include <cstdlib>
#include <filesystem>
#include <memory>
#include <random>
#include <vector>

#include "floorcast/artifacts/ray_table.hpp"

namespace fa = floorcast::artifacts;
namespace fc = floorcast::core;

namespace {

const std::filesystem::path& table_path() {
  static const std::filesystem::path p = [] {
    const auto path = std::filesystem::temp_directory_path() / "floorcast-bench-rays.h5";
    fa::RayTableMeta m;
    m.geometry = fc::GridGeometry(1000, 1000, 0.05);
    m.angles = fc::AngleBins(360);
    m.grid_sha256 = std::string(64, 'a');
    m.generator = "bench";
    fa::RayTableWriter w(path, m, std::vector<std::uint8_t>(m.geometry.cell_count(), 1));
    std::vector<std::uint16_t> rows(std::size_t(10) * 1000 * 360);
    std::mt19937 rng(1);
    for (auto& v : rows) v = std::uint16_t(rng() % 12000);
    for (int r = 0; r < 1000; r += 10) w.write_rows(r, 10, rows.data());
    w.commit();
    std::atexit([] {
      std::error_code ec;
      std::filesystem::remove(std::filesystem::temp_directory_path() / "floorcast-bench-rays.h5",
                              ec);
    });
    return path;
  }();
  return p;
}

// One block's first touch: a fresh table per batch, every block touched once.
void BM_FirstTouchPerBlock(benchmark::State& state) {
  for (auto _ : state) {
    state.PauseTiming();
    auto t = std::make_unique<fa::RayTable>(fa::RayTable::open(table_path()));
    const std::size_t blocks = t->block_count();
    state.ResumeTiming();
    for (std::size_t b = 0; b < blocks; ++b)
      benchmark::DoNotOptimize(t->view().cell_run<std::uint16_t>(b * fa::kRaysBlockCells));
    state.PauseTiming();
    state.counters["blocks"] = double(blocks);
    t.reset();
    state.ResumeTiming();
  }
  state.SetItemsProcessed(std::int64_t(state.iterations()) * 977);
}
BENCHMARK(BM_FirstTouchPerBlock)->Unit(benchmark::kMillisecond)->Iterations(5);

void BM_OpenTable(benchmark::State& state) {
  for (auto _ : state) benchmark::DoNotOptimize(fa::RayTable::open(table_path()));
}
BENCHMARK(BM_OpenTable)->Unit(benchmark::kMillisecond);

void BM_FullCheck(benchmark::State& state) {
  for (auto _ : state) {
    state.PauseTiming();
    auto t = std::make_unique<fa::RayTable>(fa::RayTable::open(table_path()));
    state.ResumeTiming();
    t->verify_all();
    state.PauseTiming();
    t.reset();
    state.ResumeTiming();
  }
  state.SetBytesProcessed(std::int64_t(state.iterations()) * 1000 * 1000 * 360 * 2);
}
BENCHMARK(BM_FullCheck)->Unit(benchmark::kMillisecond)->Iterations(5);

// A particle's lookup as the beam model does it (cell_of, cell_run, 60 beams read), over
// verified blocks (arg 1) or over a plain view of the same bytes without checks (arg 0).
void BM_Lookup(benchmark::State& state) {
  static const fa::RayTable t = [] {
    fa::RayTable table = fa::RayTable::open(table_path());
    table.verify_all();
    return table;
  }();
  const fa::RayTableView plain(t.meta().geometry, t.meta().angles, t.meta().range_scale_m,
                               t.meta().max_range_m, t.view().cell_run<std::uint16_t>(0),
                               t.cast_mask().data());
  const fa::RayTableView& v = state.range(0) ? t.view() : plain;
  std::mt19937 rng(2);
  std::uniform_real_distribution<double> u(0.0, 50.0);
  std::vector<double> xs(4096), ys(4096);
  for (std::size_t i = 0; i < xs.size(); ++i) xs[i] = u(rng), ys[i] = u(rng);
  std::size_t i = 0;
  for (auto _ : state) {
    const std::ptrdiff_t cell = v.cell_of(xs[i & 4095], ys[i & 4095]);
    ++i;
    if (cell < 0) continue;
    const std::uint16_t* run = v.cell_run<std::uint16_t>(std::size_t(cell));
    std::uint32_t sum = 0;
    for (int k = 0; k < 360; k += 6) sum += run[k];
    benchmark::DoNotOptimize(sum);
  }
}
BENCHMARK(BM_Lookup)->Arg(0)->Arg(1);

}  // namespace

BENCHMARK_MAIN();

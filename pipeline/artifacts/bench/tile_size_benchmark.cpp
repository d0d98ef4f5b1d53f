// Choosing the compact layout's tile size (docs/performance.md "Compact ray tables"): a real
// dense table (FLOORCAST_BENCH_RAYS, default build/floors/03/rays.h5 of the current directory)
// encoded in tiles of 8 .. 64 cells with encode_tile_band, then every stored tile decompressed.
// Counters: ratio = stored tiles' raw bytes / compressed bytes (and against the whole dense
// table), MiB compressed, per-tile decompression in microseconds.
#include <benchmark/benchmark.h>
#include <zstd.h>

#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <vector>

#include "floorcast/artifacts/ray_table.hpp"

namespace fa = floorcast::artifacts;

namespace {

std::filesystem::path table_path() {
  const char* e = std::getenv("FLOORCAST_BENCH_RAYS");
  return e ? e : "build/floors/03/rays.h5";
}

void BM_TileSize(benchmark::State& state) {
  const fa::RayTable dense = fa::RayTable::open(table_path());
  fa::RayTableMeta m = dense.meta();
  m.layout = fa::RayTableLayout::Compact;
  m.tile_cells = int(state.range(0));
  const int cols = m.geometry.cols(), A = m.angles.count();
  const std::size_t row_values = std::size_t(cols) * std::size_t(A);
  std::vector<std::uint16_t> band(std::size_t(m.tile_cells) * row_values);
  std::vector<fa::EncodedTile> tiles;
  for (int b = 0; b < m.tile_rows(); ++b) {
    std::fill(band.begin(), band.end(), 0);
    for (int r = 0; r < m.tile_cells && b * m.tile_cells + r < m.geometry.rows(); ++r)
      for (int c = 0; c < cols; ++c) {
        const std::size_t cell =
            std::size_t(b * m.tile_cells + r) * std::size_t(cols) + std::size_t(c);
        const std::uint16_t* run = dense.view().cell_run<std::uint16_t>(cell);
        std::copy(
            run, run + A,
            band.data() + (std::size_t(r) * std::size_t(cols) + std::size_t(c)) * std::size_t(A));
      }
    for (auto& t : fa::encode_tile_band(m, dense.cast_mask(), b, band.data()))
      tiles.push_back(std::move(t));
  }
  std::uint64_t compressed = 0;
  for (const auto& t : tiles) compressed += t.bytes.size();
  std::vector<std::uint8_t> out(m.tile_bytes());
  for (auto _ : state) {
    for (const auto& t : tiles) {
      const std::size_t n = ZSTD_decompress(out.data(), out.size(), t.bytes.data(), t.bytes.size());
      benchmark::DoNotOptimize(n);
    }
  }
  const double raw = double(tiles.size()) * double(m.tile_bytes());
  state.counters["tiles"] = double(tiles.size());
  state.counters["MiB_compressed"] = double(compressed) / (1 << 20);
  state.counters["ratio_stored"] = raw / double(compressed);
  state.counters["ratio_dense"] = double(m.table_bytes()) / double(compressed);
  state.counters["us_per_tile"] = benchmark::Counter(
      double(tiles.size()) * 1e-6,
      benchmark::Counter::kIsIterationInvariantRate | benchmark::Counter::kInvert);
  state.SetBytesProcessed(std::int64_t(state.iterations()) * std::int64_t(raw));
}
BENCHMARK(BM_TileSize)
    ->Arg(8)
    ->Arg(16)
    ->Arg(32)
    ->Arg(64)
    ->Unit(benchmark::kMillisecond)
    ->Iterations(3);

}  // namespace

BENCHMARK_MAIN();

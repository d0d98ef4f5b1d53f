// What the console costs the robot's process. BM_StatusJson: one status as the loop publishes
// it mid-route (1000 particles, a 360-beam scan, a 200-point route, 200 recent cycles) turned
// into the JSON of an SSE event; the server does this at most 5 times a second, on its own
// thread. BM_MapPng: a campus module's picture (1000 x 1000 cells at 5 cm), drawn once per
// module on its first request and then cached.
#include <benchmark/benchmark.h>

#include <cmath>
#include <random>

#include "floorcast/console/api.hpp"

namespace floorcast::console {
namespace {

void BM_StatusJson(benchmark::State& state) {
  robot::Status s;
  std::mt19937 rng(3);
  std::normal_distribution<double> n(0, 0.05);
  for (int i = 0; i < 1000; ++i) s.particles.push_back({20 + n(rng), 10 + n(rng), n(rng)});
  for (int i = 0; i < 360; ++i)
    s.scan.push_back({20 + 4 * std::cos(i * 0.01745), 10 + 4 * std::sin(i * 0.01745)});
  for (int i = 0; i < 200; ++i) s.path.push_back({20 + 0.1 * i, 10 + 0.05 * i});
  s.covariance.diagonal() << 0.0025, 0.0016, 0.0009;
  const std::vector<double> recent(200, 9.75);
  std::size_t bytes = 0;
  for (auto _ : state) {
    const std::string j = status_json(s, recent);
    bytes = j.size();
    benchmark::DoNotOptimize(j.data());
  }
  state.counters["bytes"] = double(bytes);
}
BENCHMARK(BM_StatusJson)->Unit(benchmark::kMicrosecond);

void BM_MapPng(benchmark::State& state) {
  artifacts::OccupancyGrid grid(core::GridGeometry(1000, 1000, 0.05), artifacts::Cell::Free);
  for (int r = 0; r < 1000; ++r)
    for (int c = 0; c < 1000; ++c)
      if (r % 100 < 2 || c % 120 < 2) grid.set({r, c}, artifacts::Cell::Occupied);  // rooms
  std::size_t bytes = 0;
  for (auto _ : state) {
    const auto png = map_png(grid);
    bytes = png.size();
    benchmark::DoNotOptimize(png.data());
  }
  state.counters["bytes"] = double(bytes);
}
BENCHMARK(BM_MapPng)->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace floorcast::console

BENCHMARK_MAIN();

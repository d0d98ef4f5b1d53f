// The place search that seeds a global localization (mcl/place_search.hpp) on the campus's
// module 01, the corridor of look-alike offices where `make demo KIDNAP=1` puts the robot: one
// search from a scan read off the table at the kidnap's pose (12, 10, 0), with the defaults
// (0.2 m lattice, every degree, 36 beams). Needs `make floors` ($FLOORCAST_FLOORS, else the
// build tree's floors/). docs/performance.md#place-search.
#include <benchmark/benchmark.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <vector>

#include "floorcast/artifacts/ray_table.hpp"
#include "floorcast/mcl/particle_filter.hpp"
#include "floorcast/mcl/place_search.hpp"

namespace fc = floorcast;

namespace {

void BM_PlaceSearchModule01(benchmark::State& state) {
  const char* env = std::getenv("FLOORCAST_FLOORS");
  const std::filesystem::path rays =
      std::filesystem::path(env ? env : FLOORCAST_FLOORS_DIR) / "01" / "rays.h5";
  if (!std::filesystem::exists(rays)) {
    state.SkipWithError("no campus module 01: run `make floors` (or set FLOORCAST_FLOORS)");
    return;
  }
  const fc::artifacts::RayTable table = fc::artifacts::RayTable::open(rays);
  const fc::artifacts::RayTableView& view = table.view();
  // The run loop decompresses a table that fits its cache when it opens the module
  // (ModuleTables): so here, before the timing.
  if (const fc::artifacts::TileCache* tiles = view.tiles(); tiles && tiles->holds_all())
    tiles->verify_all();
  fc::mcl::MclConfig config;  // the run's defaults: KLD, 10 000 particles for a global start
  config = config.for_table(view.max_range_m());
  fc::mcl::ParticleFilter filter(config, view);
  fc::mcl::PlaceSearch search({});
  // The scan the table gives at the pose: one beam per degree, no-returns beyond 12 m.
  const fc::core::Pose2 truth{12.0, 10.0, 0.0};
  const std::ptrdiff_t cell = view.cell_of(truth.x, truth.y);
  std::vector<float> ranges(360, 0.0f);
  for (int k = 0; k < 360; ++k) {
    const double r =
        view.range_m(std::size_t(cell), view.nearest_bin(truth.theta + k * M_PI / 180));
    ranges[std::size_t(k)] = r < config.sensor.max_range_m ? float(r) : 0.0f;
  }
  const fc::mcl::ScanView scan{0.0, M_PI / 180, ranges};
  double error_m = 0;
  for (auto _ : state) {
    const auto seeds = filter.init_global(scan, search);
    benchmark::DoNotOptimize(seeds.data());
    error_m = std::hypot(seeds.front().pose.x - truth.x, seeds.front().pose.y - truth.y);
  }
  state.counters["poses"] = double(search.scored());
  state.counters["best_off_m"] = error_m;
}
BENCHMARK(BM_PlaceSearchModule01)->Unit(benchmark::kMillisecond)->Iterations(5);

}  // namespace

BENCHMARK_MAIN();

// Navigation figures on the campus (docs/performance.md, docs/navigation.md#figures).
// BM_PathInModule and BM_Route skip when the campus artifacts are absent (`make floors`, or
// FLOORCAST_FLOORS=DIR).
#include <benchmark/benchmark.h>

#include <cstdio>
#include <memory>
#include <numbers>
#include <random>

#include "floorcast/nav/follower.hpp"
#include "floorcast/nav/route.hpp"
#include "floorcast/nav_testing/fixtures.hpp"

namespace {

namespace nav = floorcast::nav;
using floorcast::core::Vec2;
namespace core = floorcast::core;

const std::optional<std::filesystem::path>& floors() {
  static const auto dir = floorcast::nav_testing::campus_floors(FLOORCAST_FLOORS_DIR);
  return dir;
}

// A path between random free points of the module with the most triangles (the campus: 3).
void BM_PathInModule(benchmark::State& state) {
  if (!floors()) {
    state.SkipWithError("no campus artifacts (make floors)");
    return;
  }
  std::unique_ptr<nav::MeshPlanner> best;
  for (int m = 0; m < 15; ++m) {
    char nn[8];
    std::snprintf(nn, sizeof nn, "%02d", m);
    auto p = std::make_unique<nav::MeshPlanner>(
        floorcast::artifacts::read_navmesh_file(*floors() / nn / "navmesh.h5").mesh);
    if (!best || p->mesh().triangles.size() > best->mesh().triangles.size()) best = std::move(p);
  }
  core::Vec2 lo{1e300, 1e300}, hi{-1e300, -1e300};
  for (const auto v : best->mesh().vertices) {
    lo = {std::min(lo.x, v.x), std::min(lo.y, v.y)};
    hi = {std::max(hi.x, v.x), std::max(hi.y, v.y)};
  }
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> ux(lo.x, hi.x), uy(lo.y, hi.y);
  std::vector<std::pair<core::Vec2, core::Vec2>> queries;
  while (queries.size() < 512) {
    const core::Vec2 a{ux(rng), uy(rng)}, b{ux(rng), uy(rng)};
    const int ta = best->triangle_at(a), tb = best->triangle_at(b);
    if (ta >= 0 && tb >= 0 && best->region_of(ta) == best->region_of(tb))
      queries.emplace_back(a, b);
  }
  std::size_t i = 0;
  double length = 0;
  for (auto _ : state) {
    const auto& [a, b] = queries[i++ % queries.size()];
    const auto p = best->path(best->locate(a), best->locate(b));
    length += p->length_m;
    benchmark::DoNotOptimize(p);
  }
  state.counters["module"] = best->module();
  state.counters["triangles"] = double(best->mesh().triangles.size());
  state.counters["mean_length_m"] = length / double(state.iterations());
}
BENCHMARK(BM_PathInModule)->Unit(benchmark::kMicrosecond)->Repetitions(5)->ReportAggregatesOnly();

// Module A's seed to module B's seed (data/building.yaml), across floors for 0 -> 14.
void BM_Route(benchmark::State& state) {
  if (!floors()) {
    state.SkipWithError("no campus artifacts (make floors)");
    return;
  }
  const auto building = floorcast::manifest::load_building(FLOORCAST_BUILDING);
  const auto graph = nav::RouteGraph::load(*floors(), building);
  const auto& a = building.module(int(state.range(0)));
  const auto& b = building.module(int(state.range(1)));
  for (auto _ : state) {
    auto r = graph.plan({a.id, a.seeds.at(0)}, {b.id, b.seeds.at(0)});
    benchmark::DoNotOptimize(r);
  }
}
BENCHMARK(BM_Route)
    ->Args({0, 14})
    ->Args({0, 4})
    ->Unit(benchmark::kMicrosecond)
    ->Repetitions(5)
    ->ReportAggregatesOnly();

// One follower step (pure pursuit + VFH+ on a 360-beam scan of a 2 m corridor with a box).
void BM_FollowerStep(benchmark::State& state) {
  nav::FollowerConfig c;
  std::vector<core::Vec2> path;
  for (int i = 0; i <= 100; ++i) path.push_back({0.5 * i, 0.1 * std::sin(0.3 * i)});
  nav::PathFollower f(c, path);
  floorcast::io::Scan scan(360);
  for (int i = 0; i < 360; ++i) {
    const double b = -std::numbers::pi + i * std::numbers::pi / 180;
    const double s = std::abs(std::sin(b));
    double r = s > 1e-6 ? 1.0 / s : 12.0;          // walls at y = +-1
    if (std::abs(b) < 0.15) r = std::min(r, 0.9);  // a box ahead
    scan.push(float(b), float(std::min(r, 12.0)));
  }
  std::vector<nav::Event> events;
  double t = 0;
  for (auto _ : state) {
    events.clear();
    const auto cmd = f.step({1.0, 0.0, 0.05}, scan, {}, floorcast::core::time_at(t), events);
    t += 0.1;
    benchmark::DoNotOptimize(cmd);
  }
}
BENCHMARK(BM_FollowerStep)->Unit(benchmark::kMicrosecond)->Repetitions(5)->ReportAggregatesOnly();

}  // namespace

BENCHMARK_MAIN();

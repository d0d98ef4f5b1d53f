// map-tools performance targets (issue 3), on this 2-core machine:
//   BM_PlanToGrid:      a 9600 x 6784 px print (1 cm px) to a 5 cm grid, file to grid, <= 2 s
//   BM_InkPrintToGrid:  the same floor as a multi-colour print with --ink (issue 15),  <= 2.5 s
//   BM_InkOpenDoorsPrintToGrid: the same with the doors in the wall colour, --open-doors
//   BM_PolygonsNavMesh: polygons + erosion + triangulation for 500 wall polygons,   <= 1 s
#include <benchmark/benchmark.h>
#include <sys/resource.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <numbers>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <random>

#include "floorcast/core/atomic_file.hpp"
#include "floorcast/maptools/huge_pages.hpp"
#include "floorcast/maptools/navmesh_build.hpp"
#include "floorcast/maptools/plan_grid.hpp"
#include "floorcast/maptools/polyline_csv.hpp"

namespace floorcast::maptools {
namespace {

// As map-tools' main does (huge_pages.hpp), before the first image is allocated.
const bool kHugePages = (use_huge_pages_for_images(), true);

// A synthetic floor: outer wall, a grid of rooms with doorways, anti-aliased 1 px strokes.
std::filesystem::path make_print(int w, int h) {
  const auto path =
      std::filesystem::temp_directory_path() / ("floorcast-bench-" + std::to_string(w) + ".png");
  if (std::filesystem::exists(path)) return path;
  cv::Mat img(h, w, CV_8UC1, cv::Scalar(255));
  const int m = 100;
  cv::rectangle(img, {m, m}, {w - m, h - m}, cv::Scalar(0), 1, cv::LINE_AA);
  for (int x = m + 600; x < w - m; x += 600)
    for (int y = m; y < h - m; y += 500)
      cv::line(img, {x, y}, {x, std::min(h - m, y + 400)}, cv::Scalar(0), 1, cv::LINE_AA);
  for (int y = m + 500; y < h - m; y += 500)
    for (int x = m; x < w - m; x += 600)
      cv::line(img, {x, y}, {std::min(w - m, x + 480), y}, cv::Scalar(0), 1, cv::LINE_AA);
  std::vector<std::uint8_t> buf;
  cv::imencode(".png", img, buf);
  core::write_file_atomically(path, std::string(buf.begin(), buf.end()));
  return path;
}

void BM_PlanToGrid(benchmark::State& state) {
  // 9600 x 6784 px @ 1 cm -> 1920 x 1357 cells @ 5 cm, seeded.
  const auto path = make_print(9600, 6784);
  PlanGridOptions o;
  o.pixel_size_m = 0.01;
  o.resolution_m = 0.05;
  o.seeds = {{3.0, 2.5}};
  std::size_t free = 0;
  for (auto _ : state) {
    const PlanGridResult r = build_plan_grid(path, o);
    free = r.grid.count(artifacts::Cell::Free);
    benchmark::DoNotOptimize(free);
  }
  state.counters["free_cells"] = double(free);
}
BENCHMARK(BM_PlanToGrid)->Unit(benchmark::kMillisecond)->Iterations(3);

// The same floor as an architect's print: walls blue, a door leaf and swing arc in red in every
// room, furniture (green rectangles) and labels (purple text), all anti-aliased.
// With `doors_in_wall_colour`, leaves and arcs share the walls' colour (for --open-doors).
std::filesystem::path make_colour_print(int w, int h, bool doors_in_wall_colour = false) {
  const auto path = std::filesystem::temp_directory_path() /
                    ("floorcast-bench-colour-" + std::string(doors_in_wall_colour ? "doors-" : "") +
                     std::to_string(w) + ".png");
  if (std::filesystem::exists(path)) return path;
  cv::Mat img(h, w, CV_8UC3, cv::Scalar(255, 255, 255));
  const cv::Scalar walls(160, 60, 30), furniture(16, 144, 16), text(160, 32, 160);
  const cv::Scalar doors = doors_in_wall_colour ? walls : cv::Scalar(16, 16, 208);
  const int m = 100;
  for (int x = m + 150; x + 200 < w - m; x += 600)
    for (int y = m + 120; y + 200 < h - m; y += 500) {
      cv::rectangle(img, {x, y}, {x + 140, y + 70}, furniture, 2, cv::LINE_AA);
      cv::circle(img, {x + 300, y + 200}, 45, furniture, 2, cv::LINE_AA);
      cv::putText(img, "R 1." + std::to_string(x % 97), {x, y + 300}, cv::FONT_HERSHEY_SIMPLEX,
                  0.8, text, 1, cv::LINE_AA);
      cv::line(img, {x + 330, y + 380}, {x + 330, y + 290}, doors, 2, cv::LINE_AA);
      cv::ellipse(img, {x + 330, y + 380}, {90, 90}, 0, -90, 0, doors, 1, cv::LINE_AA);
    }
  cv::rectangle(img, {m, m}, {w - m, h - m}, walls, 1, cv::LINE_AA);
  for (int x = m + 600; x < w - m; x += 600)
    for (int y = m; y < h - m; y += 500)
      cv::line(img, {x, y}, {x, std::min(h - m, y + 400)}, walls, 1, cv::LINE_AA);
  for (int y = m + 500; y < h - m; y += 500)
    for (int x = m; x < w - m; x += 600)
      cv::line(img, {x, y}, {std::min(w - m, x + 480), y}, walls, 1, cv::LINE_AA);
  std::vector<std::uint8_t> buf;
  cv::imencode(".png", img, buf);
  core::write_file_atomically(path, std::string(buf.begin(), buf.end()));
  return path;
}

void BM_InkPrintToGrid(benchmark::State& state) {
  // 9600 x 6784 px colour print @ 1 cm, --ink '#1e3ca0' (the walls), -> 5 cm grid, seeded.
  const auto path = make_colour_print(9600, 6784);
  PlanGridOptions o;
  o.pixel_size_m = 0.01;
  o.resolution_m = 0.05;
  o.seeds = {{3.0, 2.5}};
  o.ink.colours = {{0x1e, 0x3c, 0xa0}};
  std::size_t free = 0;
  for (auto _ : state) {
    const PlanGridResult r = build_plan_grid(path, o);
    free = r.grid.count(artifacts::Cell::Free);
    benchmark::DoNotOptimize(free);
  }
  state.counters["free_cells"] = double(free);
}
BENCHMARK(BM_InkPrintToGrid)->Unit(benchmark::kMillisecond)->Iterations(3);

void BM_InkOpenDoorsPrintToGrid(benchmark::State& state) {
  // The same print with the doors in the wall colour, --ink '#1e3ca0' --open-doors: one door
  // symbol per room found and erased (issue 15 item 4).
  const auto path = make_colour_print(9600, 6784, true);
  PlanGridOptions o;
  o.pixel_size_m = 0.01;
  o.resolution_m = 0.05;
  o.seeds = {{3.0, 2.5}};
  o.ink.colours = {{0x1e, 0x3c, 0xa0}};
  o.open_doors = true;
  std::size_t free = 0;
  int doors = 0;
  for (auto _ : state) {
    const PlanGridResult r = build_plan_grid(path, o);
    free = r.grid.count(artifacts::Cell::Free);
    doors = r.doors_opened;
    benchmark::DoNotOptimize(free);
  }
  state.counters["free_cells"] = double(free);
  state.counters["doors_opened"] = doors;
}
BENCHMARK(BM_InkOpenDoorsPrintToGrid)->Unit(benchmark::kMillisecond)->Iterations(3);

void BM_PlanDecodeOnly(benchmark::State& state) {
  // The PNG decode alone (9600 x 6784 gray), the part no algorithm can save.
  const auto path = make_print(9600, 6784);
  for (auto _ : state) {
    cv::Mat m = cv::imread(path.string(), cv::IMREAD_UNCHANGED);
    benchmark::DoNotOptimize(m.data);
  }
}
BENCHMARK(BM_PlanDecodeOnly)->Unit(benchmark::kMillisecond)->Iterations(3);

void BM_PolygonsNavMesh(benchmark::State& state) {
  // 500 wall polygons: a 50 x 10 arrangement of 0.1 m thick rectangles with doorway gaps,
  // inside a 60 x 25 m outline; erosion 0.2 m (Roomba radius + clearance).
  std::vector<Polyline> pls;
  pls.push_back({"outline", {{0, 0}, {60, 0}, {60, 25}, {0, 25}}, {}, {}});
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> jitter(-0.05, 0.05);
  int id = 0;
  for (int i = 0; i < 50 && id < 500; ++i)
    for (int j = 0; j < 10 && id < 500; ++j, ++id) {
      const double x = 0.6 + i * 1.18, y = 0.6 + j * 2.4 + jitter(rng);
      const double len = 1.8;  // vertical wall segments leave 0.6 m doorways between them
      pls.push_back(
          {std::to_string(id), {{x, y}, {x + 0.1, y}, {x + 0.1, y + len}, {x, y + len}}, {}, {}});
    }
  NavMeshOptions o;
  o.erosion_m = 0.2;
  std::size_t triangles = 0;
  for (auto _ : state) {
    const NavMeshBuild b = build_navmesh(pls, o, "bench");
    triangles = b.mesh.triangles.size();
    benchmark::DoNotOptimize(triangles);
  }
  state.counters["polygons"] = double(pls.size() - 1);
  state.counters["triangles"] = double(triangles);
}
BENCHMARK(BM_PolygonsNavMesh)->Unit(benchmark::kMillisecond)->Iterations(3);

// Issue 16: a valid 200 000-vertex polygon (a 4.9 MB CSV: 10 cm apart on a 3.18 km circle) took
// 240 s and 7.8 GB and aborted in GMP. CSV text -> parse -> fit -> exact Booleans -> erosion ->
// triangulation. Peak RSS is the process's (getrusage), so run this benchmark alone.
void BM_PolygonsLargeRing(benchmark::State& state) {
  const int n = int(state.range(0));
  const double radius = n * 0.1 / (2 * std::numbers::pi);
  std::string csv;
  for (int k = 0; k < n; ++k) {
    char line[64];
    const double a = 2 * std::numbers::pi * k / n;
    std::snprintf(line, sizeof line, "%.6f,%.6f\n", radius * std::cos(a), radius * std::sin(a));
    csv += line;
  }
  std::size_t triangles = 0;
  for (auto _ : state) {
    const PolylineCsv parsed = parse_polyline_csv(csv, "ring.csv", "m");
    const NavMeshBuild b = build_navmesh(parsed.polylines, NavMeshOptions{}, "ring.csv");
    triangles = b.mesh.triangles.size();
    benchmark::DoNotOptimize(triangles);
  }
  rusage ru{};
  getrusage(RUSAGE_SELF, &ru);
  state.counters["csv_MB"] = double(csv.size()) / 1e6;
  state.counters["triangles"] = double(triangles);
  state.counters["peak_rss_MiB"] = double(ru.ru_maxrss) / 1024.0;
}
BENCHMARK(BM_PolygonsLargeRing)
    ->Arg(20000)
    ->Arg(200000)
    ->Unit(benchmark::kMillisecond)
    ->Iterations(1);

// The worst case the vertex limit (bounds::kMaxFittedVertices) is set by: a zigzag of 5 cm teeth
// that no simplification within 1 cm removes, so every vertex reaches the exact stages.
void BM_PolygonsZigzag(benchmark::State& state) {
  const int n = int(state.range(0));
  const double radius = n * 0.0125 / (2 * std::numbers::pi);
  Polyline z{"zig", {}, {}, {1}};
  for (int k = 0; k < n; ++k) {
    const double a = 2 * std::numbers::pi * k / n, r = radius + (k % 2 ? 0.05 : -0.05);
    z.points.push_back({r * std::cos(a), r * std::sin(a)});
  }
  std::size_t triangles = 0;
  for (auto _ : state) {
    const NavMeshBuild b = build_navmesh({z}, NavMeshOptions{}, "zigzag");
    triangles = b.mesh.triangles.size();
    benchmark::DoNotOptimize(triangles);
  }
  rusage ru{};
  getrusage(RUSAGE_SELF, &ru);
  state.counters["triangles"] = double(triangles);
  state.counters["peak_rss_MiB"] = double(ru.ru_maxrss) / 1024.0;
}
BENCHMARK(BM_PolygonsZigzag)->Arg(5000)->Arg(15000)->Unit(benchmark::kMillisecond)->Iterations(1);

}  // namespace
}  // namespace floorcast::maptools

BENCHMARK_MAIN();

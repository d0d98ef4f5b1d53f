// map-tools DXF target (issue 15), on this 2-core machine:
//   BM_DxfFloor: a DXF floor of about 20 000 entities (walls as 0.1 m LINE pieces, pillars,
//   furniture, text and doors on their own layers) -> grid at 1 cm and navmesh, <= 2 s.
#include <benchmark/benchmark.h>

#include <cmath>
#include <filesystem>
#include <numbers>

#include "floorcast/core/atomic_file.hpp"
#include "floorcast/core/error.hpp"
#include "floorcast/maptools/dxf_maps.hpp"

namespace floorcast::maptools {
namespace {

std::string num(double v) { return core::str_cat(std::round(v * 1e4) / 1e4); }

struct Writer {
  std::string s;
  std::size_t entities = 0;
  void line(const char* layer, double x0, double y0, double x1, double y1) {
    s += core::str_cat("0\nLINE\n8\n", layer, "\n10\n", num(x0), "\n20\n", num(y0), "\n11\n",
                       num(x1), "\n21\n", num(y1), "\n");
    ++entities;
  }
  // A segment as pieces of at most `piece` metres, as CAD leaves walls after many edits.
  void pieces(const char* layer, double x0, double y0, double x1, double y1, double piece) {
    const int n = std::max(1, int(std::ceil(std::hypot(x1 - x0, y1 - y0) / piece)));
    for (int k = 0; k < n; ++k)
      line(layer, x0 + (x1 - x0) * k / n, y0 + (y1 - y0) * k / n, x0 + (x1 - x0) * (k + 1) / n,
           y0 + (y1 - y0) * (k + 1) / n);
  }
  void wall(double x0, double y0, double x1, double y1) {  // a rectangle of LINE pieces
    pieces("A-WALL", x0, y0, x1, y0, 0.1);
    pieces("A-WALL", x1, y0, x1, y1, 0.1);
    pieces("A-WALL", x1, y1, x0, y1, 0.1);
    pieces("A-WALL", x0, y1, x0, y0, 0.1);
  }
  void rect(const char* layer, double x0, double y0, double x1, double y1) {
    s += core::str_cat("0\nLWPOLYLINE\n8\n", layer, "\n90\n4\n70\n1\n10\n", num(x0), "\n20\n",
                       num(y0), "\n10\n", num(x1), "\n20\n", num(y0), "\n10\n", num(x1), "\n20\n",
                       num(y1), "\n10\n", num(x0), "\n20\n", num(y1), "\n");
    ++entities;
  }
  void circle(const char* layer, double x, double y, double r) {
    s += core::str_cat("0\nCIRCLE\n8\n", layer, "\n10\n", num(x), "\n20\n", num(y), "\n40\n",
                       num(r), "\n");
    ++entities;
  }
};

// 40 x 30 m: 10 x 8 rooms of 4 x 3.75 m with 1 m doorways, two pillars and 130 pieces of
// furniture per room, ten labels per room, a door symbol per doorway.
std::filesystem::path make_floor(std::size_t& entities) {
  const auto path = std::filesystem::temp_directory_path() / "floorcast-bench-floor.dxf";
  Writer w;
  w.s = "0\nSECTION\n2\nHEADER\n9\n$INSUNITS\n70\n6\n0\nENDSEC\n0\nSECTION\n2\nENTITIES\n";
  w.rect("A-WALL", 0, 0, 40, 30);  // the outline
  for (int i = 1; i < 10; ++i)
    for (int j = 0; j < 8; ++j) w.wall(4 * i - 0.05, 3.75 * j, 4 * i + 0.05, 3.75 * j + 2.75);
  for (int j = 1; j < 8; ++j)
    for (int i = 0; i < 10; ++i) w.wall(4 * i, 3.75 * j - 0.05, 4 * i + 3, 3.75 * j + 0.05);
  for (int i = 0; i < 10; ++i)
    for (int j = 0; j < 8; ++j) {
      const double x = 4 * i, y = 3.75 * j;
      w.circle("A-WALL", x + 1.0, y + 1.9, 0.1);
      w.circle("A-WALL", x + 3.0, y + 1.9, 0.1);
      for (int k = 0; k < 26; ++k) {  // 26 desks with a chair and three cables
        const double dx = x + 0.4 + 0.6 * (k % 5), dy = y + 0.4 + 0.55 * (k / 5);
        w.rect("A-FURN", dx, dy, dx + 0.4, dy + 0.25);
        w.circle("A-FURN", dx + 0.2, dy + 0.35, 0.08);
        for (int q = 0; q < 3; ++q) w.line("A-FURN", dx + 0.1 * q, dy, dx + 0.1 * q, dy - 0.05);
      }
      for (int k = 0; k < 10; ++k) {
        w.s += core::str_cat("0\nTEXT\n8\nA-ANNO\n10\n", num(x + 0.3), "\n20\n",
                             num(y + 0.3 * k + 0.2), "\n40\n0.1\n1\nroom ", i, "-", j, "\n");
        ++w.entities;
      }
    }
  for (int j = 1; j < 8; ++j)
    for (int i = 0; i < 10; ++i) {
      w.line("A-DOOR", 4 * i + 3, 3.75 * j, 4 * i + 3, 3.75 * j + 0.9);
      w.s += core::str_cat("0\nARC\n8\nA-DOOR\n10\n", num(4 * i + 3), "\n20\n", num(3.75 * j),
                           "\n40\n0.9\n50\n0\n51\n90\n");
      ++w.entities;
    }
  w.s += "0\nENDSEC\n0\nEOF\n";
  entities = w.entities;
  core::write_file_atomically(path, w.s);
  return path;
}

void BM_DxfFloor(benchmark::State& state) {
  std::size_t entities = 0;
  const auto path = make_floor(entities);
  DxfMapOptions o;
  o.layers = {"A-WALL"};
  o.navmesh.erosion_m = 0.2;
  std::size_t free = 0, triangles = 0;
  for (auto _ : state) {
    // One reading, the polygons (erosion, triangulation) and the grid at 1 cm from them.
    const DxfMaps m = build_dxf_maps(path, o);
    const artifacts::OccupancyGrid g =
        rasterize_free_space(m.build.mesh.free_space, dxf_grid_geometry(m.drawing, o.layers, 0.01));
    free = g.count(artifacts::Cell::Free);
    triangles = m.build.mesh.triangles.size();
    benchmark::DoNotOptimize(free);
  }
  state.counters["entities"] = double(entities);
  state.counters["free_cells"] = double(free);
  state.counters["triangles"] = double(triangles);
}
BENCHMARK(BM_DxfFloor)->Unit(benchmark::kMillisecond)->Iterations(3);

}  // namespace
}  // namespace floorcast::maptools

BENCHMARK_MAIN();

// The campus generator's DXF drawings (tools/campus-gen/src/dxf_export.hpp) against its clean
// prints and polyline CSVs: the grid from the drawing matches the grid from the print, the
// navmesh from the drawing matches the one from the CSV, and the zone layer gives the same free
// space as the outline. Modules in metres, millimetres and centimetres, plain and keyed CSVs,
// one with every ring reversed.
#include <gtest/gtest.h>

#include <opencv2/imgcodecs.hpp>

#include "dxf_export.hpp"
#include "exports.hpp"
#include "floorcast/core/atomic_file.hpp"
#include "floorcast/maptools/dxf_maps.hpp"
#include "floorcast/maptools/jobs.hpp"
#include "floorcast/maptools/plan_grid.hpp"
#include "floorcast/maptools/polyline_csv.hpp"
#include "floorcast/testing/testing.hpp"

namespace floorcast::maptools {
namespace {

namespace fs = std::filesystem;

double free_area(const std::vector<artifacts::PolygonWithHoles>& free) {
  double a = 0;
  for (const auto& q : free) {
    a += std::abs(signed_area(q.outer));
    for (const auto& h : q.holes) a -= std::abs(signed_area(h));
  }
  return a;
}

double grid_iou(const artifacts::OccupancyGrid& a, const artifacts::OccupancyGrid& b) {
  std::size_t both = 0, either = 0;
  for (int r = 0; r < a.geometry().rows(); ++r)
    for (int c = 0; c < a.geometry().cols(); ++c) {
      const bool fa = a.at({r, c}) == artifacts::Cell::Free,
                 fb = b.at({r, c}) == artifacts::Cell::Free;
      both += fa && fb;
      either += fa || fb;
    }
  return either ? double(both) / double(either) : 1.0;
}

class CampusDxf : public ::testing::TestWithParam<int> {};

TEST_P(CampusDxf, DrawingGivesThePrintsGridAndTheCsvsNavmesh) {
  const campus::CampusDesign c = campus::make_campus();
  const campus::ModuleDesign& m = c.modules[std::size_t(GetParam())];
  const campus::RectilinearPlan plan = campus::plan_of(m);
  floorcast::testing::TempDir tmp;
  const fs::path dir = tmp.path();
  campus::Rng rng(2026 * 1000003ULL + std::uint64_t(m.id));
  ASSERT_TRUE(cv::imwrite((dir / "plan.png").string(), campus::render_print(m, plan, rng)));
  core::write_file_atomically(dir / "walls.csv", campus::walls_csv(m));
  core::write_file_atomically(dir / "boundary.csv", campus::boundary_csv(m));
  core::write_file_atomically(dir / "plan.dxf", campus::module_dxf(m, plan));
  const manifest::LengthUnit unit = m.csv_units == "mm"   ? manifest::LengthUnit::Millimetre
                                    : m.csv_units == "cm" ? manifest::LengthUnit::Centimetre
                                                          : manifest::LengthUnit::Metre;
  std::vector<core::Vec2> seeds;
  for (core::Vec2 s : m.seeds) seeds.push_back(campus::to_map(s));

  // The print's grid, as building.yaml configures it.
  PlanGridOptions po;
  po.pixel_size_m = 0.01;
  po.resolution_m = 0.05;
  po.seeds = seeds;
  po.boundary = read_ring_csv(dir / "boundary.csv", unit);
  const PlanGridResult printed = build_plan_grid(dir / "plan.png", po);
  ASSERT_FALSE(printed.leak);

  // The drawing's grid: walls and outline, the same seeds.
  DxfMapOptions o;
  o.layers = {campus::kWallLayer, campus::kOutlineLayer};
  o.navmesh.seeds = seeds;
  o.navmesh.erosion_m = 0.2;
  const DxfMaps maps = build_dxf_maps(dir / "plan.dxf", o);
  EXPECT_EQ(maps.build.outline.rfind("polyline LWPOLYLINE", 0), 0u) << maps.build.outline;
  const artifacts::OccupancyGrid drawn = rasterize_free_space(
      maps.build.mesh.free_space, dxf_grid_geometry(maps.drawing, o.layers, 0.05));
  ASSERT_EQ(drawn.geometry().rows(), printed.grid.geometry().rows());
  ASSERT_EQ(drawn.geometry().cols(), printed.grid.geometry().cols());
  EXPECT_EQ(drawn.geometry().origin_m(), printed.grid.geometry().origin_m());
  // The print's walls are 2 px strokes on the outlines: its cells next to a wall are lost a
  // little more often than the drawing's (exact) ones.
  EXPECT_GE(grid_iou(drawn, printed.grid), 0.97) << "module " << m.id;

  // The CSV's navmesh (boundary, the module's units) against the drawing's.
  NavMeshOptions no;
  no.erosion_m = 0.2;
  no.seeds = seeds;
  no.boundary = po.boundary;
  const PolylineCsv csv = read_polyline_csv(dir / "walls.csv", m.csv_units);
  const NavMeshBuild fromcsv = build_navmesh(csv.polylines, no, "walls.csv");
  const double a_csv = free_area(fromcsv.mesh.free_space),
               a_dxf = free_area(maps.build.mesh.free_space);
  EXPECT_NEAR(a_dxf, a_csv, 1e-3 * a_csv) << "module " << m.id;
  EXPECT_NEAR(free_area(maps.build.mesh.eroded), free_area(fromcsv.mesh.eroded),
              2e-3 * free_area(fromcsv.mesh.eroded));
  const Agreement agree = compare_free_space(drawn, fromcsv.mesh.free_space);
  EXPECT_GE(agree.iou, 0.97);
  EXPECT_LE(agree.largest_offset_m, 0.1);

  // Rooms of the zone layer minus the walls: the same free space.
  DxfMapOptions z = o;
  z.layers = {campus::kWallLayer};
  z.free_layers = {campus::kZoneLayer};
  const DxfMaps zoned = build_dxf_maps(dir / "plan.dxf", z);
  EXPECT_NEAR(free_area(zoned.build.mesh.free_space), a_dxf, 1e-6 * a_dxf);
}

// 0: metres, plain CSV; 2: every ring reversed; 7: millimetres; 12: centimetres.
INSTANTIATE_TEST_SUITE_P(Modules, CampusDxf, ::testing::Values(0, 2, 7, 12));

}  // namespace
}  // namespace floorcast::maptools

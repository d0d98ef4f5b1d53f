#include "floorcast/casters/scene.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <set>
#include <tuple>

#include "floorcast/casters_testing/test_maps.hpp"
#include "floorcast/core/error.hpp"

namespace floorcast::casters {
namespace {

// Unit edges (in cell units, as integer endpoints) covered by a set of axis-aligned segments.
std::multiset<std::tuple<int, int, int, int>> unit_cover(const std::vector<Segment>& segs,
                                                         double res) {
  std::multiset<std::tuple<int, int, int, int>> out;
  for (const auto& s : segs) {
    const int ax = int(std::lround(s.a.x / res)), ay = int(std::lround(s.a.y / res));
    const int bx = int(std::lround(s.b.x / res)), by = int(std::lround(s.b.y / res));
    EXPECT_TRUE(ax == bx || ay == by);
    for (int x = std::min(ax, bx); x < std::max(ax, bx); ++x) out.insert({x, ay, x + 1, ay});
    for (int y = std::min(ay, by); y < std::max(ay, by); ++y) out.insert({ax, y, ax, y + 1});
  }
  return out;
}

TEST(Scene, MergedRunsCoverExactlyTheUnitBoundaryEdges) {
  for (std::uint64_t seed : {1u, 2u, 3u}) {
    const artifacts::OccupancyGrid g = testmaps::floor_plan(90, 70, 0.05, seed);
    for (Border b : {Border::Wall, Border::MaxRange}) {
      const auto merged = grid_boundary_segments(g, b);
      const auto unit = grid_boundary_unit_edges(g, b);
      EXPECT_LT(merged.size(), unit.size() / 2);
      const auto cm = unit_cover(merged, 0.05), cu = unit_cover(unit, 0.05);
      EXPECT_EQ(cm, cu);  // same point set, and no unit edge twice
      EXPECT_EQ(std::set(cm.begin(), cm.end()).size(), cm.size());
    }
  }
}

TEST(Scene, RoomBoundary) {
  // 4 x 3 cells all free: with a wall border, its outline; open border, nothing.
  const artifacts::OccupancyGrid g(core::GridGeometry(3, 4, 0.5, {1.0, 2.0}),
                                   artifacts::Cell::Free);
  const auto wall = grid_boundary_segments(g, Border::Wall);
  ASSERT_EQ(wall.size(), 4u);
  EXPECT_EQ(wall[0], (Segment{{1.0, 2.0}, {3.0, 2.0}}));
  EXPECT_EQ(wall[1], (Segment{{1.0, 3.5}, {3.0, 3.5}}));
  EXPECT_TRUE(grid_boundary_segments(g, Border::MaxRange).empty());
  EXPECT_EQ(grid_boundary_unit_edges(g, Border::Wall).size(), 14u);
}

TEST(Scene, TableLattice) {
  const core::GridGeometry src(1000, 998, 0.01, {2.0, -3.0});
  const auto same = table_lattice(src, 0.01);
  EXPECT_EQ(same.factor, 1);
  EXPECT_EQ(same.geometry, src);
  const auto five = table_lattice(src, 0.05);
  EXPECT_EQ(five.factor, 5);
  EXPECT_EQ(five.geometry.rows(), 200);
  EXPECT_EQ(five.geometry.cols(), 200);  // ceil(998 / 5): covers the whole grid
  EXPECT_DOUBLE_EQ(five.geometry.resolution_m(), 0.05);
  EXPECT_EQ(five.geometry.origin_m(), src.origin_m());
  // The table centre is the centre of the source cell source_cell() names.
  const core::CellIndex t{17, 41};
  const core::Vec2 a = five.geometry.cell_center(t), b = src.cell_center(five.source_cell(t));
  EXPECT_NEAR(a.x, b.x, 1e-12);
  EXPECT_NEAR(a.y, b.y, 1e-12);
  EXPECT_EQ(table_lattice(src, 0.03).factor, 3);
}

TEST(Scene, TableLatticeRefusesWhatTheGridCannotSupport) {
  const core::GridGeometry src(100, 100, 0.01);
  auto msg = [&](double res) {
    try {
      table_lattice(src, res);
    } catch (const core::Error& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_NE(msg(0.005).find("finer"), std::string::npos);
  EXPECT_NE(msg(0.02).find("even multiple"), std::string::npos);
  EXPECT_NE(msg(0.015).find("not an integer multiple"), std::string::npos);
  EXPECT_NE(msg(0.0).find("invalid"), std::string::npos);
  EXPECT_NE(msg(NAN).find("invalid"), std::string::npos);
  EXPECT_NE(msg(3.01).find("coarser than the whole grid"), std::string::npos);
}

TEST(Scene, PointInPolygonWithHoles) {
  artifacts::PolygonWithHoles p;
  p.outer = {{0, 0}, {4, 0}, {4, 4}, {0, 4}};
  p.holes = {{{1, 1}, {1, 3}, {3, 3}, {3, 1}}};
  EXPECT_TRUE(inside(p, {0.5, 0.5}));
  EXPECT_FALSE(inside(p, {2, 2}));
  EXPECT_FALSE(inside(p, {5, 2}));
  EXPECT_TRUE(inside(p, {0, 2}));  // on the outer edge
  EXPECT_TRUE(inside(p, {1, 2}));  // on the hole's edge
  EXPECT_EQ(polygon_segments({p}).size(), 8u);
  const core::GridGeometry g(10, 10, 1.0);
  EXPECT_EQ(polygon_segments({p}, &g).size(), 12u);
}

TEST(Scene, BorderNames) {
  EXPECT_EQ(border_from_string("wall"), Border::Wall);
  EXPECT_EQ(border_from_string("max-range"), Border::MaxRange);
  EXPECT_STREQ(to_string(Border::MaxRange), "max-range");
  EXPECT_THROW(border_from_string("open"), core::Error);
}

}  // namespace
}  // namespace floorcast::casters

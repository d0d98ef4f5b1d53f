#include "floorcast/nav/mesh_planner.hpp"

#include <gtest/gtest.h>

#include <random>

#include "floorcast/core/error.hpp"
#include "floorcast/nav_testing/fixtures.hpp"

namespace floorcast::nav {
namespace {

using nav_testing::CellBox;
using nav_testing::grid_mesh;

void expect_inside(const MeshPath& p, const artifacts::NavMesh& m) {
  const auto edges = nav_testing::polygon_edges(m.eroded);
  for (std::size_t i = 0; i + 1 < p.points.size(); ++i)
    EXPECT_TRUE(nav_testing::segment_in_free_space(p.points[i], p.points[i + 1], m.eroded, edges))
        << "segment " << i << " (" << p.points[i].x << ", " << p.points[i].y << ") -> ("
        << p.points[i + 1].x << ", " << p.points[i + 1].y << ")";
}

TEST(MeshPlanner, StraightLineInAnOpenRoom) {
  const MeshPlanner pl(grid_mesh(6, 4, 1.0, {}));
  const auto a = pl.locate({0.5, 0.5}), b = pl.locate({5.5, 3.5});
  EXPECT_EQ(a.distance_m, 0.0);
  const auto p = pl.path(a, b);
  ASSERT_TRUE(p);
  ASSERT_EQ(p->points.size(), 2u);
  EXPECT_NEAR(p->length_m, std::hypot(5.0, 3.0), 1e-12);
}

TEST(MeshPlanner, BendsAtThePillarCorners) {
  // A 2 x 2 pillar in the middle of a 6 x 6 room: from (0.5, 3) to (5.5, 3) the path touches
  // two corners of the pillar, (2, 4) and (4, 4), or their mirror images.
  const auto m = grid_mesh(6, 6, 1.0, {{2, 2, 3, 3}});
  const MeshPlanner pl(m);
  const auto p = pl.path(pl.locate({0.5, 3.0}), pl.locate({5.5, 3.0}));
  ASSERT_TRUE(p);
  ASSERT_EQ(p->points.size(), 4u);
  EXPECT_NEAR(std::abs(p->points[1].y - 3.0), 1.0, 1e-12);
  EXPECT_NEAR(p->points[1].x, 2.0, 1e-12);
  EXPECT_NEAR(p->points[2].x, 4.0, 1e-12);
  EXPECT_NEAR(p->length_m, 2.0 * std::hypot(1.5, 1.0) + 2.0, 1e-12);
  expect_inside(*p, m);
}

TEST(MeshPlanner, AroundAWallEnd) {
  // A wall from the floor up to y = 4 at x in [3, 4): the path from the left to the right of
  // it bends over the wall's top corners (3, 4) and (4, 4).
  const auto m = grid_mesh(8, 6, 1.0, {{3, 0, 3, 3}});
  const MeshPlanner pl(m);
  const auto p = pl.path(pl.locate({1.0, 0.5}), pl.locate({7.0, 0.5}));
  ASSERT_TRUE(p);
  ASSERT_EQ(p->points.size(), 4u);
  EXPECT_EQ(p->points[1], (core::Vec2{3.0, 4.0}));
  EXPECT_EQ(p->points[2], (core::Vec2{4.0, 4.0}));
  EXPECT_NEAR(p->length_m, std::hypot(2.0, 3.5) + 1.0 + std::hypot(3.0, 3.5), 1e-12);
}

TEST(MeshPlanner, ProjectsAPointInsideAPillarAndRefusesBeyondTheTolerance) {
  const MeshPlanner pl(grid_mesh(6, 6, 1.0, {{2, 2, 3, 3}}));
  const auto loc = pl.locate({2.3, 3.0});
  EXPECT_NEAR(loc.point.x, 2.0, 1e-12);
  EXPECT_NEAR(loc.point.y, 3.0, 1e-12);
  EXPECT_NEAR(loc.distance_m, 0.3, 1e-12);
  EXPECT_NO_THROW(pl.locate_within({2.3, 3.0}, 0.5, "goal"));
  try {
    pl.locate_within({2.7, 3.0}, 0.5, "goal");
    FAIL() << "no refusal";
  } catch (const core::Error& e) {
    const std::string msg = e.what();
    EXPECT_NE(msg.find("goal (2.7, 3)"), std::string::npos) << msg;
    EXPECT_NE(msg.find("nearest reachable point is (2, 3)"), std::string::npos) << msg;
  }
  const auto off = pl.locate({-1.0, 7.0});  // off the map, beyond the corner
  EXPECT_EQ(off.point, (core::Vec2{0.0, 6.0}));
}

TEST(MeshPlanner, SeparateRegionsHaveNoPath) {
  const MeshPlanner pl(grid_mesh(6, 4, 1.0, {{3, 0, 3, 3}}));
  EXPECT_EQ(pl.region_count(), 2);
  EXPECT_FALSE(pl.path(pl.locate({1, 1}), pl.locate({5, 1})));
}

TEST(MeshPlanner, BlockedTrianglesAreAvoided) {
  const auto m = grid_mesh(6, 3, 1.0, {});
  const MeshPlanner pl(m);
  const auto a = pl.locate({0.5, 1.5}), b = pl.locate({5.5, 1.5});
  TriangleMask mask(m.triangles.size(), 0);
  // Block the middle column except its top cell: the path must climb over y = 2.
  for (std::size_t t = 0; t < m.triangles.size(); ++t) {
    core::Vec2 c{};
    for (int k = 0; k < 3; ++k) c = c + (1.0 / 3.0) * m.vertices[std::size_t(m.triangles[t][k])];
    if (c.x > 2.0 && c.x < 4.0 && c.y < 2.0) mask[t] = 1;
  }
  const auto p = pl.path(a, b, mask);
  ASSERT_TRUE(p);
  for (std::size_t i = 1; i + 1 < p->points.size(); ++i) EXPECT_GE(p->points[i].y, 2.0 - 1e-12);
  EXPECT_GT(p->length_m, 5.0);
}

// The funnel's path against the exact shortest path among the polygons (visibility graph +
// Dijkstra) on random rooms: never shorter, at most 1 % longer, every segment in free space.
TEST(MeshPlanner, MatchesTheVisibilityGraphOracleOnRandomRooms) {
  std::mt19937 rng(20261215);
  int compared = 0, exact = 0;
  double worst = 1.0;
  for (int room = 0; room < 40; ++room) {
    const int cols = 8 + int(rng() % 8), rows = 6 + int(rng() % 8);
    std::vector<CellBox> holes;
    for (int k = 0; k < 6; ++k) {
      const int c0 = 1 + int(rng() % unsigned(cols - 3)), r0 = 1 + int(rng() % unsigned(rows - 3));
      const CellBox h{c0, r0, std::min(cols - 2, c0 + int(rng() % 3)),
                      std::min(rows - 2, r0 + int(rng() % 3))};
      bool ok = true;  // pillars apart by a cell, so the rings are simple and disjoint
      for (const auto& o : holes)
        if (h.col0 <= o.col1 + 1 && o.col0 <= h.col1 + 1 && h.row0 <= o.row1 + 1 &&
            o.row0 <= h.row1 + 1)
          ok = false;
      if (ok) holes.push_back(h);
    }
    const double cell = 0.5 + 0.1 * (rng() % 10);
    const auto m = grid_mesh(cols, rows, cell, holes, {1.5, -2.0}, rng());
    const MeshPlanner pl(m);
    std::uniform_real_distribution<double> ux(1.5, 1.5 + cols * cell), uy(-2.0, -2.0 + rows * cell);
    // Every other query on the cell lattice's half steps: on mesh edges and vertices, and in
    // line with pillar sides, where the funnel meets its degenerate cases.
    auto snap = [&](core::Vec2 p) {
      return core::Vec2{1.5 + std::round((p.x - 1.5) / (0.5 * cell)) * 0.5 * cell,
                        -2.0 + std::round((p.y + 2.0) / (0.5 * cell)) * 0.5 * cell};
    };
    for (int q = 0; q < 16; ++q) {
      core::Vec2 s{ux(rng), uy(rng)}, t{ux(rng), uy(rng)};
      if (q % 2) s = snap(s), t = snap(t);
      if (pl.triangle_at(s) < 0 || pl.triangle_at(t) < 0) continue;
      const auto p = pl.path(pl.locate(s), pl.locate(t));
      ASSERT_TRUE(p);
      const double oracle = nav_testing::oracle_shortest_length(s, t, m.eroded);
      ASSERT_TRUE(std::isfinite(oracle));
      EXPECT_GE(p->length_m, oracle - 1e-9) << "room " << room << " query " << q;
      EXPECT_LE(p->length_m, oracle * 1.01)
          << "room " << room << " query " << q << " from (" << s.x << ", " << s.y << ") to (" << t.x
          << ", " << t.y << ") via " << p->points.size() << " points";
      if (p->length_m > oracle * 1.01) {
        for (auto v : p->points) std::printf("  (%.4f, %.4f)\n", v.x, v.y);
        for (auto h : holes)
          std::printf("  hole %d %d %d %d cell %.2f\n", h.col0, h.row0, h.col1, h.row1, cell);
      }
      EXPECT_NEAR(p->length_m, path_length(p->points), 1e-9);
      expect_inside(*p, m);
      worst = std::max(worst, p->length_m / oracle);
      exact += p->length_m <= oracle + 1e-9;
      ++compared;
    }
  }
  EXPECT_GT(compared, 400);
  std::printf("oracle: %d paths, %d exact, worst ratio %.6f\n", compared, exact, worst);
}

}  // namespace
}  // namespace floorcast::nav

#include "floorcast/logs/render.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "floorcast/core/error.hpp"

namespace floorcast::logs {
namespace {

// A 4 m x 3 m room with walls at x = 0.02, 4.02 and y = 0.02, 3.02 (off the cell boundaries,
// where a hit's cell would be a matter of rounding); scans cast analytically from inside.
double room_range(core::Vec2 p, double th) {
  const double dx = std::cos(th), dy = std::sin(th);
  double t = 1e9;
  if (dx > 1e-12) t = std::min(t, (4.02 - p.x) / dx);
  if (dx < -1e-12) t = std::min(t, (0.02 - p.x) / dx);
  if (dy > 1e-12) t = std::min(t, (3.02 - p.y) / dy);
  if (dy < -1e-12) t = std::min(t, (0.02 - p.y) / dy);
  return t;
}

Log room_log(const core::Pose2& mount = {}) {
  Log log;
  for (const core::Pose2 robot :
       {core::Pose2{1, 1, 0}, core::Pose2{3, 2, 2}, core::Pose2{2, 1.5, -1}}) {
    ScanRecord s;
    s.angle_min_rad = 0;
    s.angle_increment_rad = 2 * std::numbers::pi / 720;
    const core::Pose2 laser = robot.compose(mount);
    for (int i = 0; i < 720; ++i)
      s.ranges.push_back(
          float(room_range(laser.position(), laser.theta + i * s.angle_increment_rad)));
    s.ranges[5] = 0.0f;  // a no-return marks nothing
    s.reference = robot;
    log.scans.push_back(s);
  }
  ScanRecord no_ref;  // a scan without a reference pose is ignored
  no_ref.ranges = {1.0f};
  log.scans.push_back(no_ref);
  return log;
}

void check_room(const RenderedGrid& g) {
  const auto& G = g.geometry;
  auto at = [&](double x, double y) {
    const auto c = G.cell_containing({x, y});
    return c ? artifacts::Cell(g.cells[G.linear(*c)]) : artifacts::Cell(255);
  };
  EXPECT_EQ(at(2.0, 1.5), artifacts::Cell::Free);  // inside: free
  EXPECT_EQ(at(0.5, 2.5), artifacts::Cell::Free);
  EXPECT_EQ(at(2.0, 0.03), artifacts::Cell::Occupied);  // the walls: occupied
  EXPECT_EQ(at(4.01, 1.0), artifacts::Cell::Occupied);
  EXPECT_EQ(at(1.0, 3.01), artifacts::Cell::Occupied);
  EXPECT_EQ(at(-0.3, 1.5),
            artifacts::Cell::Unknown);  // beyond the walls (inside the margin): unknown
  EXPECT_EQ(at(2.0, 3.3), artifacts::Cell::Unknown);
  // Walls are thin: no free cell outside the room, no occupied cell well inside it.
  for (std::size_t i = 0; i < g.cells.size(); ++i) {
    const core::Vec2 c = G.cell_center(G.cell_at(i));
    const bool inside = c.x > 0.12 && c.x < 3.92 && c.y > 0.12 && c.y < 2.92;
    const bool outside = c.x < -0.08 || c.x > 4.12 || c.y < -0.08 || c.y > 3.12;
    if (inside) {
      EXPECT_NE(artifacts::Cell(g.cells[i]), artifacts::Cell::Occupied) << c.x << "," << c.y;
    }
    if (outside) {
      EXPECT_EQ(artifacts::Cell(g.cells[i]), artifacts::Cell::Unknown) << c.x << "," << c.y;
    }
  }
}

TEST(Render, FreeAlongBeamsOccupiedAtHits) {
  RenderOptions o;
  o.resolution_m = 0.05;
  const RenderedGrid g = render_scans(room_log(), o);
  EXPECT_EQ(g.scans_used, 3u);
  EXPECT_EQ(g.beams_used, 3u * 719u);
  EXPECT_NEAR(g.geometry.resolution_m(), 0.05, 1e-15);
  check_room(g);
}

TEST(Render, AppliesTheMountingOffset) {
  RenderOptions o;
  o.mount = {0.2, -0.1, 0.4};
  check_room(render_scans(room_log(o.mount), o));
}

TEST(Render, RefusesBadInput) {
  RenderOptions o;
  o.resolution_m = 0;
  EXPECT_THROW(render_scans(room_log(), o), core::Error);
  EXPECT_THROW(render_scans(Log{}, RenderOptions{}), core::Error);
  o.resolution_m = 1e-4;  // 40 000 x 30 000 cells
  EXPECT_THROW(render_scans(room_log(), o), core::Error);
}

}  // namespace
}  // namespace floorcast::logs

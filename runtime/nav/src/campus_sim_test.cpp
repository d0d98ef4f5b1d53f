// The follower on the campus (skips without `make floors`): random routes inside every
// module, driven by the kinematic simulation with the module's ray table as the LIDAR, first
// on the map as drawn, then with 5 unmapped boxes dropped on each path. CI runs 2 routes per
// module; FLOORCAST_SIM_ROUTES=100 runs the full count (docs/navigation.md#figures).
// FLOORCAST_SIM_OUT=DIR writes each module's first boxed trajectory, and every boxed run that
// fails, as CSV + PNG there (follow-NN[-route]).
#include <gtest/gtest.h>

#include <cstdio>
#include <fstream>
#include <random>

#include "floorcast/artifacts/ray_table.hpp"
#include "floorcast/core/atomic_file.hpp"
#include "floorcast/nav/sim.hpp"
#include "floorcast/nav_testing/fixtures.hpp"
#include "floorcast/picture/picture.hpp"

namespace floorcast::nav {
namespace {

int routes_per_module() {
  const char* env = std::getenv("FLOORCAST_SIM_ROUTES");
  return env && *env ? std::max(1, std::atoi(env)) : 2;
}

MapRanges table_ranges(const artifacts::RayTable& table) {
  // The table as a core::RangeSource: the range of the cell holding o in the nearest angle bin.
  return [view = table.view()](core::Vec2 o, double angle) { return view.range_m(o, angle); };
}

void write_outputs(const std::filesystem::path& dir, int module, int route,
                   const artifacts::NavMesh& mesh, const std::vector<core::Vec2>& path,
                   const std::vector<Box>& boxes, const SimResult& r) {
  std::filesystem::create_directories(dir);
  char name[32];
  if (route == 0)
    std::snprintf(name, sizeof name, "follow-%02d", module);
  else
    std::snprintf(name, sizeof name, "follow-%02d-%d", module, route);
  std::string csv = "t,x,y,theta\n";
  char line[96];
  for (std::size_t i = 0; i < r.trajectory.size(); ++i) {
    std::snprintf(line, sizeof line, "%.1f,%.4f,%.4f,%.4f\n", 0.1 * double(i), r.trajectory[i].x,
                  r.trajectory[i].y, r.trajectory[i].theta);
    csv += line;
  }
  core::write_file_atomically(dir / (std::string(name) + ".csv"), csv);
  core::Vec2 lo{1e300, 1e300}, hi{-1e300, -1e300};
  for (const auto& poly : mesh.free_space)
    for (const auto p : poly.outer) {
      lo = {std::min(lo.x, p.x), std::min(lo.y, p.y)};
      hi = {std::max(hi.x, p.x), std::max(hi.y, p.y)};
    }
  const double ppm = picture::MapCanvas::fit_scale(hi - lo, 900);
  picture::Canvas canvas(int((hi.x - lo.x) * ppm) + 2, int((hi.y - lo.y) * ppm) + 2);
  picture::MapCanvas map(canvas, lo, ppm);
  auto ring = [&](const artifacts::Ring& rr, picture::Rgb c) {
    for (std::size_t i = 0; i < rr.size(); ++i) map.line(rr[i], rr[(i + 1) % rr.size()], c);
  };
  for (const auto& poly : mesh.free_space) {
    ring(poly.outer, picture::kBlack);
    for (const auto& h : poly.holes) ring(h, picture::kBlack);
  }
  for (const auto& poly : mesh.eroded) {
    ring(poly.outer, picture::kLightGrey);
    for (const auto& h : poly.holes) ring(h, picture::kLightGrey);
  }
  for (std::size_t i = 0; i + 1 < path.size(); ++i) map.line(path[i], path[i + 1], picture::kBlue);
  for (const auto& b : boxes)
    canvas.rect(int(map.px(b.centre.x - b.half_m)), int(map.py(b.centre.y + b.half_m)),
                int(map.px(b.centre.x + b.half_m)), int(map.py(b.centre.y - b.half_m)),
                picture::kOrange);
  for (std::size_t i = 0; i + 1 < r.trajectory.size(); ++i)
    map.line(r.trajectory[i].position(), r.trajectory[i + 1].position(), picture::kRed, 2);
  picture::write_png(canvas, dir / (std::string(name) + ".png"));
}

TEST(CampusSimulation, RandomRoutesReachTheirGoalsWithAndWithoutBoxes) {
  const auto dir = nav_testing::campus_floors(FLOORCAST_FLOORS_DIR);
  if (!dir) GTEST_SKIP() << "no campus artifacts in " << FLOORCAST_FLOORS_DIR << " (make floors)";
  const int n = routes_per_module();
  const char* out_env = std::getenv("FLOORCAST_SIM_OUT");
  FollowerConfig fc;
  SimConfig sc;
  int total = 0, reached = 0, too_close = 0, boxed_total = 0, boxed_ok = 0;
  double worst_clearance = 1e300;
  std::mt19937 rng(11);
  for (int module = 0; module < 15; ++module) {
    char nn[8];
    std::snprintf(nn, sizeof nn, "%02d", module);
    const MeshPlanner pl(artifacts::read_navmesh_file(*dir / nn / "navmesh.h5").mesh);
    const auto table = artifacts::RayTable::open(*dir / nn / "rays.h5");
    const auto ranges = table_ranges(table);
    const auto walls = nav_testing::polygon_edges(pl.mesh().free_space);
    core::Vec2 lo{1e300, 1e300}, hi{-1e300, -1e300};
    for (const auto v : pl.mesh().vertices) {
      lo = {std::min(lo.x, v.x), std::min(lo.y, v.y)};
      hi = {std::max(hi.x, v.x), std::max(hi.y, v.y)};
    }
    std::uniform_real_distribution<double> ux(lo.x, hi.x), uy(lo.y, hi.y), u01(0, 1);
    for (int k = 0; k < n; ++k) {
      std::optional<MeshPath> p;
      while (!p || p->length_m < 4.0) {
        const core::Vec2 a{ux(rng), uy(rng)}, b{ux(rng), uy(rng)};
        if (pl.triangle_at(a) < 0 || pl.triangle_at(b) < 0) continue;
        p = pl.path(pl.locate(a), pl.locate(b));
      }
      const auto r = simulate(fc, pl, p->points, walls, ranges, {}, sc);
      ++total;
      reached += r.reached;
      too_close += r.min_wall_clearance_m < fc.robot_radius_m;
      worst_clearance = std::min(worst_clearance, r.min_wall_clearance_m);
      if (!r.reached)
        for (const auto q : p->points) std::printf("  path (%.3f, %.3f)\n", q.x, q.y);
      EXPECT_TRUE(r.reached) << "module " << module << " route " << k << ": " << r.time_s << " s, "
                             << r.bumps << " bumps, " << r.replans << " replans";
      EXPECT_GE(r.min_wall_clearance_m, fc.robot_radius_m) << "module " << module << " route " << k;
      // Five 0.3 m boxes on the path, 1 m or more from its ends.
      std::vector<Box> boxes;
      PathFollower arc(fc, p->points);
      for (int b = 0; b < 5; ++b) {
        const double s = 1.0 + u01(rng) * (p->length_m - 2.0);
        double acc = 0;
        for (std::size_t i = 0; i + 1 < p->points.size(); ++i) {
          const double l = norm(p->points[i + 1] - p->points[i]);
          if (acc + l >= s) {
            boxes.push_back(
                {p->points[i] + ((s - acc) / l) * (p->points[i + 1] - p->points[i]), 0.15});
            break;
          }
          acc += l;
        }
      }
      const auto rb = simulate(fc, pl, p->points, walls, ranges, boxes, sc);
      ++boxed_total;
      boxed_ok += rb.reached && rb.bumps == 0 && !rb.box_collision;
      if (!(rb.reached && rb.bumps == 0 && !rb.box_collision))
        std::printf("module %d route %d with boxes: reached %d, %d bumps, %d replans, %.0f s\n",
                    module, k, int(rb.reached), rb.bumps, rb.replans, rb.time_s);
      if (out_env && (k == 0 || !(rb.reached && rb.bumps == 0 && !rb.box_collision)))
        write_outputs(out_env, module, k, pl.mesh(), p->points, boxes, rb);
    }
  }
  std::printf(
      "campus simulation: %d/%d routes reached, %d closer than the radius (worst %.3f m);"
      " with 5 boxes %d/%d reached without contact (%.1f %%)\n",
      reached, total, too_close, worst_clearance, boxed_ok, boxed_total,
      100.0 * boxed_ok / boxed_total);
  EXPECT_EQ(reached, total);
  // The figure: >= 95 % reach the goal with boxes and without contact.
  EXPECT_GE(double(boxed_ok), 0.95 * boxed_total);
}

}  // namespace
}  // namespace floorcast::nav

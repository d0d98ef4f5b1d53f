// floorcast follow-sim --floors DIR --building FILE --module M --from x,y --to x,y [--boxes N]
//                      [--seed S] --out traj.csv [--png traj.png]
// Thin: plans the path on the module's mesh, drops N unmapped boxes on it, drives it with
// nav's kinematic simulation (the module's ray table as the LIDAR, or the drawn walls when the
// module has no rays.h5), writes the trajectory and prints the outcome.
// docs/navigation.md#floorcast-follow-sim.
#include <algorithm>
#include <cstdio>
#include <random>
#include <string>

#include "commands.hpp"
#include "floorcast/artifacts/navmesh.hpp"
#include "floorcast/artifacts/ray_table.hpp"
#include "floorcast/core/atomic_file.hpp"
#include "floorcast/core/error.hpp"
#include "floorcast/core/file_io.hpp"
#include "floorcast/core/parse.hpp"
#include "floorcast/manifest/building.hpp"
#include "floorcast/nav/sim.hpp"
#include "floorcast/picture/picture.hpp"

namespace fc = floorcast;
namespace pic = floorcast::picture;

namespace {

using Walls = std::vector<std::pair<fc::core::Vec2, fc::core::Vec2>>;

Walls drawn_walls(const fc::artifacts::NavMesh& mesh) {
  Walls walls;
  auto add = [&](const fc::artifacts::Ring& r) {
    for (std::size_t i = 0; i < r.size(); ++i) walls.emplace_back(r[i], r[(i + 1) % r.size()]);
  };
  for (const auto& p : mesh.free_space) {
    add(p.outer);
    for (const auto& h : p.holes) add(h);
  }
  return walls;
}

// `count` boxes of 0.3 m centred on the path at uniform random arc lengths 1 m or more from
// its ends (all at the middle when the path is shorter than 2 m).
std::vector<fc::nav::Box> drop_boxes(const std::vector<fc::core::Vec2>& path, int count,
                                     unsigned seed) {
  std::vector<fc::nav::Box> boxes;
  const double length = fc::nav::path_length(path);
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u01(0.0, 1.0);
  for (int b = 0; b < count; ++b) {
    const double s = length > 2.0 ? 1.0 + u01(rng) * (length - 2.0) : 0.5 * length;
    double acc = 0.0;
    for (std::size_t i = 0; i + 1 < path.size(); ++i) {
      const double l = norm(path[i + 1] - path[i]);
      if (l > 0 && acc + l >= s) {
        boxes.push_back({path[i] + ((s - acc) / l) * (path[i + 1] - path[i]), 0.15});
        break;
      }
      acc += l;
    }
  }
  return boxes;
}

void draw(const fc::artifacts::NavMesh& mesh, const std::vector<fc::core::Vec2>& path,
          const std::vector<fc::nav::Box>& boxes, const fc::nav::SimResult& r,
          const std::string& png) {
  fc::core::Vec2 lo{1e300, 1e300}, hi{-1e300, -1e300};
  for (const auto& poly : mesh.free_space)
    for (const auto p : poly.outer) {
      lo = {std::min(lo.x, p.x), std::min(lo.y, p.y)};
      hi = {std::max(hi.x, p.x), std::max(hi.y, p.y)};
    }
  if (!(hi.x > lo.x)) fc::core::fail("follow-sim --png: the module has no free space drawn");
  lo = lo - fc::core::Vec2{0.5, 0.5};
  hi = hi + fc::core::Vec2{0.5, 0.5};
  const double ppm = pic::MapCanvas::fit_scale(hi - lo, 1200);
  pic::Canvas canvas(int((hi.x - lo.x) * ppm) + 1, int((hi.y - lo.y) * ppm) + 1, pic::kWhite);
  pic::MapCanvas map(canvas, lo, ppm);
  auto ring = [&](const fc::artifacts::Ring& rr, pic::Rgb c) {
    for (std::size_t i = 0; i < rr.size(); ++i) map.line(rr[i], rr[(i + 1) % rr.size()], c);
  };
  for (const auto& poly : mesh.eroded) {
    ring(poly.outer, pic::kLightGrey);
    for (const auto& h : poly.holes) ring(h, pic::kLightGrey);
  }
  for (const auto& poly : mesh.free_space) {
    ring(poly.outer, pic::kBlack);
    for (const auto& h : poly.holes) ring(h, pic::kBlack);
  }
  for (std::size_t i = 0; i + 1 < path.size(); ++i) map.line(path[i], path[i + 1], pic::kBlue);
  for (const auto& b : boxes)
    canvas.rect(int(map.px(b.centre.x - b.half_m)), int(map.py(b.centre.y + b.half_m)),
                int(map.px(b.centre.x + b.half_m)), int(map.py(b.centre.y - b.half_m)),
                pic::kOrange);
  for (std::size_t i = 0; i + 1 < r.trajectory.size(); ++i)
    map.line(r.trajectory[i].position(), r.trajectory[i + 1].position(), pic::kRed, 2);
  map.disc(path.front(), 5.0, pic::kGreen);
  map.disc(path.back(), 5.0, pic::kPurple);
  pic::write_png(canvas, png);
}

}  // namespace

void floorcast::app::add_follow_sim_command(CLI::App& app) {
  struct Options {
    std::string floors, building, from, to, out, png;
    int module = -1, boxes = 0;
    unsigned seed = 1;
    fc::nav::SimConfig sim;
  };
  auto o = std::make_shared<Options>();
  auto* cmd = app.add_subcommand(
      "follow-sim", "drive a planned path in the kinematic simulation, with unmapped boxes");
  cmd->add_option("--floors", o->floors, "the modules' artifacts (build/floors or a bundle)")
      ->required();
  cmd->add_option("--building", o->building, "the building manifest (data/building.yaml)")
      ->required();
  cmd->add_option("--module", o->module, "the module id")->required();
  cmd->add_option("--from", o->from, "start x,y (metres, the module's frame)")->required();
  cmd->add_option("--to", o->to, "goal x,y")->required();
  cmd->add_option("--boxes", o->boxes, "unmapped 0.3 m boxes dropped on the path")
      ->capture_default_str();
  cmd->add_option("--seed", o->seed, "seed of the boxes' places")->capture_default_str();
  cmd->add_option("--max-time", o->sim.max_time_s, "give up after this long (s)")
      ->capture_default_str();
  cmd->add_option("--out", o->out, "trajectory CSV to write (t,x,y,theta)")->required();
  cmd->add_option("--png", o->png, "picture: map, path, boxes, trajectory");
  cmd->callback([o] {
    bool reached = false;
    try {
      if (o->boxes < 0 || o->boxes > 1000)
        fc::core::fail("--boxes ", o->boxes, ": expected 0 .. 1000");
      if (!(o->sim.max_time_s > 0 && o->sim.max_time_s <= 86400))
        fc::core::fail("--max-time ", o->sim.max_time_s, ": expected 0 < s <= 86400");
      const auto from = fc::core::parse_point(o->from, "--from");
      const auto to = fc::core::parse_point(o->to, "--to");
      const auto building = fc::manifest::load_building(o->building);
      building.module(o->module);  // throws naming the known ids
      char nn[16];
      std::snprintf(nn, sizeof nn, "%02d", o->module);
      const std::filesystem::path dir = std::filesystem::path(o->floors) / nn;
      for (const std::string& out : {o->out, o->png})
        if (!out.empty())
          fc::core::refuse_output_over_input(out, out == o->out ? "--out" : "--png",
                                             {o->building, dir / "navmesh.h5", dir / "rays.h5"});
      const fc::nav::MeshPlanner planner(fc::artifacts::read_navmesh_file(dir / "navmesh.h5").mesh);
      const fc::nav::RouteOptions route;
      const auto a = planner.locate_within(from, route.snap_tolerance_m, "start");
      const auto b = planner.locate_within(to, route.snap_tolerance_m, "goal");
      const auto path = planner.path(a, b);
      if (!path)
        fc::core::fail("module ", o->module, ": no path from (", from.x, ", ", from.y, ") to (",
                       to.x, ", ", to.y, ") on the mesh (separate regions)");
      auto points = path->points;
      if (points.size() < 2) points.push_back(points.back());
      const auto walls = drawn_walls(planner.mesh());
      // The LIDAR: the module's table (nearest cell and angle bin), else the drawn walls.
      std::optional<fc::artifacts::RayTable> table;
      fc::nav::MapRanges ranges;
      if (std::filesystem::exists(dir / "rays.h5")) {
        table.emplace(fc::artifacts::RayTable::open(dir / "rays.h5"));
        ranges = [view = &table->view()](fc::core::Vec2 p, double angle) {
          return view->range_m(p, angle);
        };
      } else {
        ranges = fc::nav::segment_ranges(walls, o->sim.max_range_m);
      }
      const auto boxes = drop_boxes(points, o->boxes, o->seed);
      const fc::nav::FollowerConfig follower;
      const auto r = fc::nav::simulate(follower, planner, points, walls, ranges, boxes, o->sim);
      std::string csv = "t,x,y,theta\n";
      char line[128];
      for (std::size_t i = 0; i < r.trajectory.size(); ++i) {
        std::snprintf(line, sizeof line, "%.2f,%.4f,%.4f,%.4f\n", o->sim.dt_s * double(i),
                      r.trajectory[i].x, r.trajectory[i].y, r.trajectory[i].theta);
        csv += line;
      }
      fc::core::write_file_atomically(o->out, csv);
      if (!o->png.empty()) draw(planner.mesh(), points, boxes, r, o->png);
      std::printf("path: %.2f m, %zu points, %d boxes, LIDAR from %s\n", path->length_m,
                  points.size(), o->boxes, table ? "rays.h5" : "the drawn walls");
      std::printf(
          "%s after %.1f s; %d bumps, %d replans, box contact %s, min wall clearance %.3f m "
          "(robot radius %.2f m) -> %s\n",
          r.reached ? "reached" : "NOT reached", r.time_s, r.bumps, r.replans,
          r.box_collision ? "yes" : "no", r.min_wall_clearance_m, follower.robot_radius_m,
          o->out.c_str());
      reached = r.reached;
    } catch (const std::exception& e) {
      std::fprintf(stderr, "floorcast: %s\n", e.what());
      throw CLI::RuntimeError(1);
    }
    if (!reached) throw CLI::RuntimeError(2);  // the outcome was printed
  });
}

#include "floorcast/nav/sim.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "floorcast/core/error.hpp"
#include "floorcast/nav/detour.hpp"

namespace floorcast::nav {

namespace {

// Distance along the ray o + t (cos a, sin a) to segment pq, or +inf.
double ray_segment(core::Vec2 o, core::Vec2 d, core::Vec2 p, core::Vec2 q) {
  const core::Vec2 e = q - p;
  const double den = cross(d, e);
  if (std::abs(den) < 1e-15) return 1e300;
  const double t = cross(p - o, e) / den, u = cross(p - o, d) / den;
  return (t >= 0 && u >= 0 && u <= 1) ? t : 1e300;
}

double ray_box(core::Vec2 o, core::Vec2 d, const Box& b) {
  // Slab test (Kay & Kajiya 1986).
  double t0 = 0.0, t1 = 1e300;
  const double lo[2] = {b.centre.x - b.half_m, b.centre.y - b.half_m};
  const double hi[2] = {b.centre.x + b.half_m, b.centre.y + b.half_m};
  const double oo[2] = {o.x, o.y}, dd[2] = {d.x, d.y};
  for (int k = 0; k < 2; ++k) {
    if (std::abs(dd[k]) < 1e-15) {
      if (oo[k] < lo[k] || oo[k] > hi[k]) return 1e300;
      continue;
    }
    double a = (lo[k] - oo[k]) / dd[k], c = (hi[k] - oo[k]) / dd[k];
    if (a > c) std::swap(a, c);
    t0 = std::max(t0, a);
    t1 = std::min(t1, c);
    if (t0 > t1) return 1e300;
  }
  return t0;
}

double box_distance(core::Vec2 p, const Box& b) {
  const double dx = std::max(std::abs(p.x - b.centre.x) - b.half_m, 0.0);
  const double dy = std::max(std::abs(p.y - b.centre.y) - b.half_m, 0.0);
  return std::hypot(dx, dy);
}

double wall_distance(core::Vec2 p, const std::vector<std::pair<core::Vec2, core::Vec2>>& walls) {
  double d = 1e300;
  for (const auto& [a, b] : walls) d = std::min(d, norm(closest_on_segment(p, a, b) - p));
  return d;
}

// The points of `path` from arc length s on (the first one interpolated).
std::vector<core::Vec2> path_from(const std::vector<core::Vec2>& path, double s) {
  std::vector<core::Vec2> out;
  double acc = 0.0;
  for (std::size_t i = 0; i + 1 < path.size(); ++i) {
    const double l = norm(path[i + 1] - path[i]);
    if (out.empty() && acc + l >= s)
      out.push_back(l > 0 ? path[i] + ((s - acc) / l) * (path[i + 1] - path[i]) : path[i]);
    if (!out.empty()) out.push_back(path[i + 1]);
    acc += l;
  }
  if (out.empty()) out.push_back(path.back());
  return out;
}

}  // namespace

TriangleMask block_disc(const MeshPlanner& planner, core::Vec2 centre, double radius_m) {
  const auto& m = planner.mesh();
  TriangleMask mask(m.triangles.size(), 0);
  for (std::size_t t = 0; t < m.triangles.size(); ++t) {
    const auto& tri = m.triangles[t];
    const core::Vec2 a = m.vertices[std::size_t(tri[0])], b = m.vertices[std::size_t(tri[1])],
                     c = m.vertices[std::size_t(tri[2])];
    const bool inside = cross(b - a, centre - a) >= 0 && cross(c - b, centre - b) >= 0 &&
                        cross(a - c, centre - c) >= 0;
    const double d = std::min({norm(closest_on_segment(centre, a, b) - centre),
                               norm(closest_on_segment(centre, b, c) - centre),
                               norm(closest_on_segment(centre, c, a) - centre)});
    if (inside || d < radius_m) mask[t] = 1;
  }
  return mask;
}

MapRanges segment_ranges(std::vector<std::pair<core::Vec2, core::Vec2>> walls, double max_range_m) {
  return [walls = std::move(walls), max_range_m](core::Vec2 o, double angle) {
    const core::Vec2 d{std::cos(angle), std::sin(angle)};
    double r = max_range_m;
    for (const auto& [p, q] : walls) r = std::min(r, ray_segment(o, d, p, q));
    return r;
  };
}

SimResult simulate(const FollowerConfig& fc, const MeshPlanner& planner,
                   const std::vector<core::Vec2>& path,
                   const std::vector<std::pair<core::Vec2, core::Vec2>>& walls,
                   const MapRanges& ranges, const std::vector<Box>& boxes, const SimConfig& sim) {
  if (path.size() < 2) core::fail("simulate: a path needs two points");
  SimResult res;
  const core::Vec2 goal = path.back();
  const core::Vec2 d0 = path[1] - path[0];
  core::Pose2 pose{path[0].x, path[0].y, std::atan2(d0.y, d0.x)};
  PathFollower follower(fc, path, sim.goal_heading_rad);
  io::Scan scan(std::size_t(sim.beams));
  io::Hazards hazards;
  struct Temporary {
    core::Vec2 centre;
    double since_s;
  };
  std::vector<Temporary> temporary;
  std::vector<Event> events;
  const double r = fc.robot_radius_m;
  DetourConfig detour;
  detour.robot_radius_m = fc.robot_radius_m;
  detour.inflate_m = fc.robot_radius_m + fc.stop_margin_m;
  detour.lidar_mount = fc.lidar_mount;
  for (double t = 0.0; t < sim.max_time_s; t += sim.dt_s) {
    res.trajectory.push_back(pose);
    res.min_wall_clearance_m =
        std::min(res.min_wall_clearance_m, wall_distance(pose.position(), walls));
    if (follower.reached() && norm(goal - pose.position()) <= sim.goal_tolerance_m) {
      res.reached = true;
      res.time_s = t;
      return res;
    }
    // The scan in the LIDAR frame (mounted at the robot's origin in the simulation).
    scan.clear();
    for (int i = 0; i < sim.beams; ++i) {
      const double b = -std::numbers::pi + 2.0 * std::numbers::pi * i / sim.beams;
      const double a = pose.theta + b;
      double range = std::min(ranges(pose.position(), a), sim.max_range_m);
      const core::Vec2 dir{std::cos(a), std::sin(a)};
      for (const auto& box : boxes) range = std::min(range, ray_box(pose.position(), dir, box));
      scan.push(float(b), range >= sim.max_range_m ? 0.0f : float(range));
    }
    events.clear();
    const auto cmd = follower.step(pose, scan, hazards, core::time_at(t), events);
    for (const auto& e : events) {
      if (e.kind == EventKind::Bump) ++res.bumps;
      if (e.kind != EventKind::Blocked) continue;
      // Replan around the blockage: a temporary obstacle on the mesh, forgotten after the
      // decay time; the new path starts where the robot stands.
      temporary.push_back({e.where, t});
      std::erase_if(temporary,
                    [&](const Temporary& o) { return t - o.since_s > sim.obstacle_decay_s; });
      // First a detour on the fine grid round what the scan shows; the mesh replan below
      // for when none joins the path inside the window (a doorway really closed).
      if (auto d = plan_detour(planner, pose, scan,
                               path_from(follower.path(), follower.travelled_m()), detour)) {
        follower = PathFollower(fc, *d, sim.goal_heading_rad);
        ++res.replans;
        continue;
      }
      const auto from = planner.locate(pose.position());
      const auto to = planner.locate(goal);
      auto masked_path = [&](double radius_m) {
        TriangleMask mask(planner.mesh().triangles.size(), 0);
        for (const auto& o : temporary) {
          const auto m = block_disc(planner, o.centre, radius_m);
          for (std::size_t k = 0; k < mask.size(); ++k) mask[k] |= m[k];
        }
        mask[std::size_t(from.triangle)] = 0;
        mask[std::size_t(to.triangle)] = 0;
        return planner.path(from, to, mask);
      };
      // The mesh's triangles are coarse: a disc that closes a doorway with a box beside it
      // shrinks until a corridor opens; with none, a fresh path from where the robot stands
      // (it may have been pushed off its corridor, e.g. through a door by the avoidance).
      std::optional<MeshPath> p;
      for (const double radius : {0.25, 0.1, 0.0})
        if ((p = masked_path(radius))) break;
      if (!p) p = planner.path(from, to);
      if (p) {
        auto pts = p->points;
        pts.front() = pose.position();
        follower = PathFollower(fc, pts, sim.goal_heading_rad);
        ++res.replans;
      }
    }
    // Unicycle motion over dt (exact arcs).
    core::Pose2 next = pose;
    const double v = cmd.v_mps, w = cmd.omega_radps, dt = sim.dt_s;
    if (std::abs(w) < 1e-9) {
      next.x += v * dt * std::cos(pose.theta);
      next.y += v * dt * std::sin(pose.theta);
    } else {
      next.x += v / w * (std::sin(pose.theta + w * dt) - std::sin(pose.theta));
      next.y -= v / w * (std::cos(pose.theta + w * dt) - std::cos(pose.theta));
      next.theta = core::wrap_angle(pose.theta + w * dt);
    }
    // A box in the way presses the bumper and the base does not move (it stops on a bump).
    hazards = {};
    bool contact = false;
    for (const auto& box : boxes) {
      if (box_distance(next.position(), box) < r) {
        contact = true;
        const core::Vec2 rel = pose.inverse().transform(box.centre);
        (std::atan2(rel.y, rel.x) > 0 ? hazards.bump_left : hazards.bump_right) = true;
        if (box_distance(pose.position(), box) < r - 1e-9) res.box_collision = true;
      }
    }
    if (!contact)
      pose = next;
    else if (v < 0 || std::abs(v) < 1e-9)
      pose = next;  // backing off or turning frees it
  }
  res.time_s = sim.max_time_s;
  return res;
}

}  // namespace floorcast::nav

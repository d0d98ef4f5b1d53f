#pragma once
// A kinematic differential-drive simulation for the follower: the robot integrates the
// commands exactly (unicycle arcs), a simulated LIDAR reads the map's ranges (a ray table or
// the drawn walls) and the unmapped boxes, a box in contact presses the bumper, and a Blocked
// report replans around a temporary obstacle on the mesh. Used by the tests and benchmarks;
// no I/O. docs/navigation.md#simulation.
#include <functional>
#include <optional>
#include <vector>

#include "floorcast/nav/follower.hpp"
#include "floorcast/nav/mesh_planner.hpp"

namespace floorcast::nav {

struct Box {
  core::Vec2 centre;
  double half_m = 0.15;  // half the side of an axis-aligned square box
};

// The mapped world's range from `origin` along `angle` (map frame), max_range when none.
using MapRanges = std::function<double(core::Vec2 origin, double angle)>;

struct SimConfig {
  double dt_s = 0.1;          // one control step (the LIDAR at 10 Hz)
  double max_time_s = 900.0;  // give up after this long
  int beams = 360;
  double max_range_m = 12.0;
  double obstacle_decay_s = 30.0;  // a temporary obstacle on the mesh is forgotten after this
  double goal_tolerance_m = 0.15;  // reached = the follower's goal tolerance, checked again here
  std::optional<double> goal_heading_rad;  // the heading to end in (map frame); none = any
};

struct SimResult {
  bool reached = false;
  bool box_collision = false;           // the robot's disc overlapped a box
  double min_wall_clearance_m = 1e300;  // closest approach of the robot centre to a drawn wall
  double time_s = 0.0;
  int bumps = 0, replans = 0;
  std::vector<core::Pose2> trajectory;
};

// A triangle mask blocking every triangle within `radius_m` of `centre`.
TriangleMask block_disc(const MeshPlanner& planner, core::Vec2 centre, double radius_m);

// Ray casting against segments (walls), for fixtures without a ray table.
MapRanges segment_ranges(std::vector<std::pair<core::Vec2, core::Vec2>> walls, double max_range_m);

// Drives the path from its first point (heading along its first segment) to its end.
SimResult simulate(const FollowerConfig& follower, const MeshPlanner& planner,
                   const std::vector<core::Vec2>& path,
                   const std::vector<std::pair<core::Vec2, core::Vec2>>& walls,
                   const MapRanges& ranges, const std::vector<Box>& boxes, const SimConfig& sim);

}  // namespace floorcast::nav

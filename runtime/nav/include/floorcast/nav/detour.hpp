#pragma once
// A local detour around what the LIDAR sees: the navigation mesh is coarse (a doorway is one or
// two triangles), so blocking triangles around a box beside a door closes the door. When the
// follower reports Blocked, the caller plans on a fine grid over a window round the robot: free
// = on the mesh (which keeps the walls' clearance) and farther than `inflate_m` from every
// return of the latest scan; A* (8-connected, octile heuristic; Hart, Nilsson & Raphael 1968)
// to the farthest free point of the path ahead inside the window, string-pulled on the grid,
// then the rest of the path. Pure computation. docs/navigation.md#simulation.
#include <optional>
#include <vector>

#include "floorcast/core/pose.hpp"
#include "floorcast/io/scan.hpp"
#include "floorcast/nav/mesh_planner.hpp"

namespace floorcast::nav {

struct DetourConfig {
  double cell_m = 0.03;       // grid cell side
  double window_m = 2.5;      // half the side of the square window round the robot
  double inflate_m = 0.22;    // robot radius + the follower's stop margin
  double start_free_m = 0.3;  // round the robot only returns within the radius + 1 cm block
  double robot_radius_m = 0.17;
  core::Pose2 lidar_mount;  // the LIDAR frame in the robot frame
  void validate() const;
};

// The new path from the robot's position: the detour, then `path` from the point it rejoins;
// nullopt when no free point of the path ahead is reachable inside the window. `path_ahead`
// is the rest of the current path, from the robot's projection onto it to the goal.
std::optional<std::vector<core::Vec2>> plan_detour(const MeshPlanner& planner,
                                                   const core::Pose2& pose, const io::Scan& scan,
                                                   const std::vector<core::Vec2>& path_ahead,
                                                   const DetourConfig& config);

}  // namespace floorcast::nav

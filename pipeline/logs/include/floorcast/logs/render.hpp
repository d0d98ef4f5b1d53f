#pragma once
// Renders a log's scans at their reference poses into an occupancy grid (`map-tools from-log`),
// so that a real log yields its own map: cells a beam crosses are free, the cell it ends in is
// occupied, the rest unknown.
#include <cstdint>
#include <vector>

#include "floorcast/artifacts/occupancy_grid.hpp"
#include "floorcast/core/geometry.hpp"
#include "floorcast/logs/log.hpp"

namespace floorcast::logs {

struct RenderOptions {
  double resolution_m = 0.05;
  // Readings at or beyond this are no-returns and mark nothing (CARMEN logs write 81.83 m; the
  // reader has already turned those into 0, which also marks nothing).
  double max_range_m = 81.83;
  double margin_m = 0.5;  // around the bounding box of poses and end points
  // A cell that beams end in is occupied when hits >= occupied_ratio * (hits + pass-throughs):
  // people walking by are hit a few times and crossed many more.
  double occupied_ratio = 0.25;
  core::Pose2 mount;  // LIDAR pose in the robot frame (the reference poses are robot poses)
};

struct RenderedGrid {
  core::GridGeometry geometry{1, 1, 1.0};
  // Row-major, row 0 at the bottom, as grid.h5's /occupancy: floorcast::artifacts::Cell codes
  // (occupancy_grid.hpp), so artifacts::OccupancyGrid(geometry, cells) takes them as they are.
  std::vector<std::uint8_t> cells;
  std::size_t scans_used = 0;
  std::size_t beams_used = 0;
};

// Throws when no scan has a reference pose.
RenderedGrid render_scans(const Log& log, const RenderOptions& options);

}  // namespace floorcast::logs

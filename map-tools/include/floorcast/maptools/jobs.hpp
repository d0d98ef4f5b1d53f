#pragma once
// What each map-tools subcommand does, as library calls the CLI and the tests share: options
// from building.yaml, the run, its outputs (written atomically), and the one-line summary.
#include <filesystem>
#include <optional>
#include <string>

#include "floorcast/artifacts/occupancy_grid.hpp"
#include "floorcast/core/pose.hpp"
#include "floorcast/manifest/building.hpp"
#include "floorcast/maptools/navmesh_build.hpp"
#include "floorcast/maptools/plan_grid.hpp"

namespace floorcast::maptools {

// A ring from a CSV (the first polyline of the file), in metres.
artifacts::Ring read_ring_csv(const std::filesystem::path& path, manifest::LengthUnit unit);

// A module's grid options from building.yaml: plan scale, resolution, gap, origin, seeds,
// boundary (read with the module's csv_units).
PlanGridOptions plan_grid_options(const manifest::ModuleSpec& module);
// A module's polygon options: erosion robot_radius_m + clearance_m, boundary, seeds, portals.
NavMeshOptions navmesh_options(const manifest::Building& building,
                               const manifest::ModuleSpec& module);

struct GridJob {
  std::filesystem::path plan;                     // CAD print, or
  std::optional<std::filesystem::path> from_ros;  // a ROS map_server YAML to import
  bool ignore_yaw = false;
  PlanGridOptions options;
  double ros_resolution_m = 0;  // --res for an imported ROS map (0 = keep its resolution)
  int module = -1;
  std::filesystem::path out_dir;
  // Other files the command read (building.yaml, the boundary CSV): no output may be one of them.
  std::vector<std::filesystem::path> inputs;
};

// The outputs of every grid-making command (grid, from-log), each written atomically: DIR/grid.h5,
// DIR/grid.pgm + DIR/grid.yaml (ROS trinary) and DIR/preview.png (seeds green, closed openings
// magenta), committed together: a failure writing any leaves none. DIR is created when missing.
void write_grid_outputs(const std::filesystem::path& dir, const artifacts::OccupancyGrid& grid,
                        const artifacts::GridProvenance& provenance,
                        const std::vector<core::Vec2>& seeds = {},
                        const std::vector<ClosedOpening>& closed = {});

// Writes write_grid_outputs' files and returns the summary line; refuses an output that is an
// input (--out naming the plan's or the ROS map's directory). On a leak it writes only
// DIR/preview.png (showing the leak) and throws, naming the opening's location and width.
std::string run_grid_job(const GridJob& job);

// `map-tools from-log`: a laser log's scans rendered at its reference poses
// (floorcast::logs::render_scans, docs/log-format.md) into a grid.
struct FromLogJob {
  std::filesystem::path log;  // CARMEN or floorcast log with reference poses (.gz accepted)
  double resolution_m = 0.05;
  double max_range_m = 81.83;    // readings at or beyond this are no-returns
  double margin_m = 0.5;         // unknown border around the scanned area
  double occupied_ratio = 0.25;  // occupied when hits >= ratio * (hits + pass-throughs)
  core::Pose2 mount;             // LIDAR pose on the robot (m, m, rad)
  int module = -1;
  std::filesystem::path out_dir;
};

// Writes write_grid_outputs' files (no seeds) and returns the summary line.
std::string run_from_log_job(const FromLogJob& job);

struct PolygonsJob {
  std::filesystem::path walls;
  manifest::LengthUnit units = manifest::LengthUnit::Metre;
  bool units_explicit = false;
  NavMeshOptions options;
  std::optional<std::filesystem::path>
      grid;  // compare with this grid (default DIR/grid.h5 if present)
  std::filesystem::path out_dir;
  std::vector<std::filesystem::path> inputs;  // as GridJob::inputs
};

// Writes DIR/navmesh.h5 and DIR/navmesh.png (together or neither); refuses an output that is an
// input; reports agreement with the grid when there is one.
std::string run_polygons_job(const PolygonsJob& job);

// `map-tools layers`: the inks of a coloured print with their shares and guesses (ink.hpp), and
// with out_dir its contact sheet DIR/layers.png. A .dxf is the DXF branch's (not here yet).
struct LayersJob {
  std::filesystem::path plan;
  std::optional<std::filesystem::path> out_dir;
  double pixel_size_m = 0.01;  // scales the guess's lengths
  double tolerance = 48;
  std::optional<double> unit_m;  // a .dxf drawing: metres per drawing unit ($INSUNITS when unset)
};
// A print: its ink colours (ink.hpp); a .dxf drawing: its layers (dxf_maps.hpp).
std::string run_layers_job(const LayersJob& job);

// `map-tools fit`: the fitted, repaired rings as a keyed CSV in metres (written atomically).
std::string run_fit_job(const std::filesystem::path& walls, manifest::LengthUnit units,
                        bool units_explicit, const FitOptions& fit,
                        const std::filesystem::path& out);

}  // namespace floorcast::maptools

#pragma once
// The static building as the world simulator sees it (docs/simulator.md): every module's
// occupancy grid (grid.h5) with its doorways opened, the exact grid caster over it, its doors
// to the modules beside it, its lift cars, and its navigation mesh (where people walk).
//
// Ground truth is the grid, cast exactly (casters::GridDdaCaster, Amanatides & Woo 1987), not
// the ray table: the runtime's table must not be its own oracle.
//
// Doorways. map-tools closes a module's outline across its doors (the `boundary` ring), so in
// grid.h5 a door is sealed by the outline's cells. The world opens it: the blocking cells within
// one cell of the door segment, and at least half a cell inside its ends (the jambs stay), are
// free. A point beyond a module's grid is looked up in the grids of the modules its doors lead
// to (the frames differ by the building offsets, docs/frames.md), so the robot's disc and the
// LIDAR's rays pass from one module into the next; anything else beyond the grid is a wall.
//
// Lift cars (the contract of issue 12): a box 1.2 m deep behind the lift door segment, as wide
// as the segment plus 0.2 m, on the side away from the module's navmesh; not in any map. Its
// three walls stop rays and the robot; its door line is closed while it rides. A car beyond
// the module's grid (its lift door on the outline) is added to the grid (ModuleMap::cover_cars).
#include <array>
#include <filesystem>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "floorcast/artifacts/occupancy_grid.hpp"
#include "floorcast/casters/casters.hpp"
#include "floorcast/core/pose.hpp"
#include "floorcast/manifest/building.hpp"
#include "floorcast/nav/mesh_planner.hpp"

namespace floorcast::sim_world {

inline constexpr double kCarDepthM = 1.2;     // contract: the car is 1.2 m deep
inline constexpr double kCarMarginM = 0.1;    // ... and 0.2 m wider than its door
inline constexpr double kInsideDepthM = 0.5;  // inside: the centre >= 0.5 m behind the door line

struct Door {
  std::string id;
  core::Vec2 a, b;  // the passage in this module's frame
  int to_module = -1;
  core::Vec2 shift;  // this module's frame -> the other's: p + shift (building offsets)
};

// A lift car at one module's lift door. Frame: `corner` is the door line's end beside `a`
// pushed 0.1 m outwards, `u` runs along the door towards `b`, `n` into the car.
struct LiftCar {
  struct Destination {
    std::string portal;
    int module = -1;
    int car = -1;          // index of the car at the other end, in that module
    core::Pose2 to_other;  // this module's frame -> the other's (the portal's rigid map)
    int floors = 1;        // |floor difference|
  };
  std::string id;  // the portal ids that share this door, joined by '+'
  core::Vec2 a, b;
  core::Vec2 corner, u, n;
  double width_m = 0, depth_m = kCarDepthM;
  std::vector<Destination> destinations;

  // (along the door from `corner`, behind the door line)
  core::Vec2 local(core::Vec2 p) const { return {dot(p - corner, u), dot(p - corner, n)}; }
  // The robot centre is inside: at least 0.5 m behind the door line, within the box.
  bool inside(core::Vec2 p) const;
  // The three walls (side, back, side) and the door line.
  std::array<casters::Segment, 3> walls() const;
  casters::Segment door_line() const;
};

class ModuleMap {
 public:
  ModuleMap(const manifest::ModuleSpec& spec, artifacts::OccupancyGrid grid,
            std::optional<artifacts::NavMesh> mesh);

  int id() const { return id_; }
  int floor() const { return floor_; }
  core::Vec2 offset() const { return offset_; }
  const core::GridGeometry& geometry() const { return geometry_; }
  const artifacts::OccupancyGrid& grid() const { return grid_; }  // doorways opened
  bool blocks_cell(core::CellIndex c) const {
    return !grid_.geometry().contains(c) || grid_.at(c) != artifacts::Cell::Free;
  }
  const casters::GridDdaCaster& caster() const { return *caster_; }
  const std::vector<Door>& doors() const { return doors_; }
  const std::vector<LiftCar>& cars() const { return cars_; }
  const nav::MeshPlanner* planner() const { return planner_.get(); }

 private:
  friend class BuildingMap;
  void open_doorway(const Door& d);
  // A car that stands beyond the grid (a lift door on the module's outline): the grid grows on
  // its own lattice to hold it, walls all round except the car's inside.
  void cover_cars();

  int id_, floor_;
  core::Vec2 offset_;
  core::GridGeometry geometry_;
  artifacts::OccupancyGrid grid_;
  std::unique_ptr<casters::GridDdaCaster> caster_;
  std::vector<Door> doors_;
  std::vector<LiftCar> cars_;
  std::unique_ptr<nav::MeshPlanner> planner_;
};

class BuildingMap {
 public:
  // Every module of the manifest from floors_dir/NN/grid.h5 (and navmesh.h5: required for lift
  // cars, whose side it decides, and for people). Throws naming the file that is missing or bad.
  static BuildingMap load(const std::filesystem::path& floors_dir,
                          const std::filesystem::path& building_file);

  const ModuleMap& module(int id) const;  // throws naming the id and the known ones
  const std::vector<ModuleMap>& modules() const { return modules_; }
  const manifest::Building& building() const { return building_; }
  double robot_radius_m() const { return building_.robot_radius_m; }

  // Whether the cell (row, col) of module m's lattice stops rays and bodies; beyond m's grid,
  // the cell of a module a door of m leads to, else a wall.
  bool blocked(int m, core::CellIndex c) const;
  // The distance from p (module m) to the nearest blocking cell of the static map within
  // `reach` (reach when none), and the nearest point of it.
  double wall_distance(int m, core::Vec2 p, double reach, core::Vec2* nearest = nullptr) const;
  // The static map's range from p along the unit direction d within module m's grid, up to
  // max_m; left_grid: the ray stopped because it left the grid (a door may take it on).
  struct Hit {
    double range_m = 0;
    bool left_grid = false;
  };
  Hit cast(int m, core::Vec2 p, core::Vec2 d, double max_m) const;
  // A point beyond module m's grid that lies in the grid of a module one of m's doors leads
  // to: that module and the point in its frame.
  std::optional<std::pair<int, core::Vec2>> through_door(int m, core::Vec2 p) const;

 private:
  explicit BuildingMap(manifest::Building b) : building_(std::move(b)) {}
  std::size_t index_of(int id) const;

  manifest::Building building_;
  std::vector<ModuleMap> modules_;
};

}  // namespace floorcast::sim_world

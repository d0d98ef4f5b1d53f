#pragma once
// Routes across the modules of a building: the route graph has the portal ends of
// building.yaml (doors between modules of a floor, lifts between floors) as nodes, edges
// inside a module weighted by the mesh path between its portals (computed when the graph is
// loaded), door edges by the few centimetres across the doorway and lift edges by a waiting
// and riding time. A route is a sequence of per-module legs, each in its module's own map
// frame, with the hand-over pose at each portal in both frames. docs/navigation.md.
#include <filesystem>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "floorcast/core/pose.hpp"
#include "floorcast/manifest/building.hpp"
#include "floorcast/nav/mesh_planner.hpp"

namespace floorcast::nav {

struct ModulePoint {
  int module = -1;
  core::Vec2 p;  // metres, that module's map frame
};

struct RouteOptions {
  // A start or goal this far off the mesh (m) is moved onto it; farther is refused.
  double snap_tolerance_m = 0.5;
  // A portal's midpoint may lie this far (m) from the mesh: the mesh ends radius + clearance
  // short of the walls the doorway is cut into (0.2 m on the campus).
  double portal_tolerance_m = 0.6;
  double nominal_speed_mps = 0.3;  // converts path lengths into the graph's seconds
  double lift_wait_s = 60.0;       // waiting for the car at the lift door
  double lift_ride_s_per_floor = 15.0;
  void validate() const;
};

// The route at a portal: where the robot leaves one module and enters the next.
struct HandOver {
  std::string portal_id;
  artifacts::PortalKind kind = artifacts::PortalKind::Door;
  int from_module = -1, to_module = -1;
  int to_floor = 0;
  core::Pose2 in_from;  // at the portal's midpoint in from_module's frame, facing out of it
  core::Pose2 in_to;    // the same place in to_module's frame, facing into it
};

struct RouteLeg {
  int module = -1;
  // Waypoints in the module's frame: the start (or the entry portal's midpoint), the mesh
  // path, and the exit portal's midpoint (or the goal).
  std::vector<core::Vec2> points;
  double length_m = 0.0;
};

// The states a lift hand-over goes through (docs/navigation.md#lifts): the follower stops at
// the door and reports WaitAtDoor; the main loop moves it on as the car comes and goes.
enum class LiftState { WaitAtDoor, Enter, Ride, Leave };
const char* to_string(LiftState s);

struct Route {
  std::vector<RouteLeg> legs;       // at least one
  std::vector<HandOver> handovers;  // handovers[i] joins legs[i] and legs[i + 1]
  double length_m = 0.0;            // driven metres, all legs
  double cost_s = 0.0;              // graph cost: driving at the nominal speed + lifts
  // The heading to face at the goal (the last leg's module frame, radians); none = any.
  std::optional<double> goal_heading_rad;
  std::vector<int> modules() const;  // in order of visit
};

class RouteGraph {
 public:
  // The modules' planners (one per module id) and the building's portals; computes every
  // in-module portal-to-portal path. Portals whose midpoints are off the mesh by more than
  // the tolerance are left out of the graph and named by unusable_portals().
  RouteGraph(const manifest::Building& building,
             std::map<int, std::shared_ptr<const MeshPlanner>> planners, RouteOptions options = {});
  // Reads DIR/NN/navmesh.h5 for every module of the building.
  static RouteGraph load(const std::filesystem::path& floors_dir,
                         const manifest::Building& building, RouteOptions options = {});

  // The cheapest route, or throws floorcast::core::Error naming why there is none (a point off the
  // mesh beyond the tolerance, an unknown module, no portal path).
  Route plan(ModulePoint from, ModulePoint to) const;

  const MeshPlanner& planner(int module) const;
  const RouteOptions& options() const { return options_; }
  const std::vector<std::string>& unusable_portals() const { return unusable_; }
  std::size_t edge_count() const;

  // The frame change between two modules: translation by the building offsets.
  core::Vec2 to_module_frame(core::Vec2 p, int from_module, int to_module) const;

 private:
  struct End {  // one side of a portal, in its module
    int portal = -1;
    int module = -1;
    core::Vec2 mid;     // portal midpoint, module frame
    MeshLocation near;  // nearest mesh point
  };
  struct Edge {
    int to = -1;
    double cost_s = 0.0;
    double length_m = 0.0;
    std::vector<core::Vec2> points;  // in-module path (empty for portal crossings)
  };

  std::vector<manifest::PortalSpec> portals_;
  std::map<int, core::Vec2> offset_;
  std::map<int, int> floor_;
  std::map<int, std::shared_ptr<const MeshPlanner>> planners_;
  RouteOptions options_;
  std::vector<End> ends_;
  std::vector<std::vector<Edge>> edges_;
  std::vector<std::string> unusable_;
};

}  // namespace floorcast::nav

namespace floorcast::nav {

// route.csv (docs/navigation.md#routecsv): header `module,x,y`, one row per waypoint in
// order, metres in that module's frame; a portal's midpoint is the last row of one module and
// the first of the next.
std::string route_csv(const Route& route);

}  // namespace floorcast::nav

#include "fixture.hpp"

#include <unistd.h>

#include <fstream>
#include <string>

#include "floorcast/artifacts/navmesh.hpp"
#include "floorcast/artifacts/occupancy_grid.hpp"

namespace floorcast::sim_world::testing {

namespace {

using artifacts::Cell;
constexpr double kRes = 0.05;

// Cells [r0, r1] x [c0, c1] (inclusive) set free.
void clear(artifacts::OccupancyGrid& g, int r0, int r1, int c0, int c1) {
  for (int r = r0; r <= r1; ++r)
    for (int c = c0; c <= c1; ++c) g.set({r, c}, Cell::Free);
}

// A rectangle room as drawn, eroded by 0.2 m, two triangles.
artifacts::NavMesh room_mesh(int module, core::Vec2 lo, core::Vec2 hi) {
  artifacts::NavMesh m;
  m.module = module;
  m.robot_radius_m = 0.2;
  m.free_space.push_back({{lo, {hi.x, lo.y}, hi, {lo.x, hi.y}}, {}});
  const core::Vec2 a{lo.x + 0.2, lo.y + 0.2}, c{hi.x - 0.2, hi.y - 0.2};
  m.eroded.push_back({{a, {c.x, a.y}, c, {a.x, c.y}}, {}});
  m.vertices = {a, {c.x, a.y}, c, {a.x, c.y}};
  m.triangles = {{0, 1, 2}, {0, 2, 3}};
  m.adjacency = {{-1, -1, 1}, {0, -1, -1}};
  m.validate();
  return m;
}

void write_module(const std::filesystem::path& floors, int id, const artifacts::OccupancyGrid& g,
                  const artifacts::NavMesh& mesh) {
  char name[8];
  std::snprintf(name, sizeof name, "%02d", id);
  const auto dir = floors / name;
  std::filesystem::create_directories(dir);
  artifacts::write_grid_file(dir / "grid.h5", g, {"sim_world fixture", "", "sim_world_test", id});
  artifacts::write_navmesh_file(dir / "navmesh.h5", mesh,
                                {"sim_world fixture", "", "sim_world_test"});
}

// Modules 1 and 2: the room right of the door, the lift shaft above it.
artifacts::OccupancyGrid upper_module(bool door_to_module0, bool lift_on_outline) {
  artifacts::OccupancyGrid g(core::GridGeometry(lift_on_outline ? 81 : 121, 121, kRes),
                             Cell::Occupied);
  clear(g, 5, 73, 7, 115);                      // the room: y 0.25..3.70, x 0.35..5.80
  if (door_to_module0) clear(g, 29, 51, 1, 6);  // the door's gap; column 0 stays (the outline)
  if (lift_on_outline) {
    clear(g, 74, 80, 60, 79);  // the lift door's gap through the upper wall, to the grid's edge
  } else {
    clear(g, 74, 78, 60, 79);   // the lift door's gap in the upper wall: x 3.00..4.00
    clear(g, 79, 110, 55, 84);  // the shaft: y 3.95..5.55, x 2.75..4.25
  }
  return g;
}

}  // namespace

FixtureBuilding::FixtureBuilding(const std::string& name, bool lift_on_outline)
    : dir(std::filesystem::temp_directory_path() /
          ("fc_sim_world_" + name + "_" + std::to_string(::getpid()))),
      floors(dir / "floors"),
      building(dir / "building.yaml") {
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(floors);
  std::ofstream(dir / "plan.png") << "not read: the manifest only needs the file to exist\n";

  artifacts::OccupancyGrid m0(core::GridGeometry(81, 121, kRes), Cell::Occupied);
  clear(m0, 5, 73, 5, 113);     // the room: y 0.25..3.70, x 0.25..5.70
  clear(m0, 29, 51, 114, 119);  // the door's gap; column 120 stays (the outline)
  write_module(floors, 0, m0, room_mesh(0, {0.25, 0.25}, {5.70, 3.70}));
  write_module(floors, 1, upper_module(true, lift_on_outline),
               room_mesh(1, {0.35, 0.25}, {5.80, 3.70}));
  // Module 2's drawing includes the shaft (as the campus's do): its mesh cannot tell the car's
  // side, its free space can.
  auto mesh2 = room_mesh(2, {0.35, 0.25}, {5.80, 3.70});
  mesh2.free_space[0].outer = {{0.35, 0.25}, {5.80, 0.25}, {5.80, 3.70}, {4.00, 3.70},
                               {4.00, 3.95}, {4.25, 3.95}, {4.25, 5.55}, {2.75, 5.55},
                               {2.75, 3.95}, {3.00, 3.95}, {3.00, 3.70}, {0.35, 3.70}};
  write_module(floors, 2, upper_module(false, lift_on_outline), mesh2);

  std::ofstream(building) << R"(format_version: 1
name: sim_world fixture
robot_radius_m: 0.17
modules:
  - id: 0
    plan: plan.png
    floor: 0
    building_offset_m: [0, 0]
  - id: 1
    plan: plan.png
    floor: 0
    building_offset_m: [6, 0]
  - id: 2
    plan: plan.png
    floor: 1
    building_offset_m: [6, 0]
portals:
  - id: d00-01
    kind: door
    from: {module: 0, segment: [[6.01, 1.41], [6.01, 2.61]]}
    to: {module: 1, segment: [[0.01, 1.41], [0.01, 2.61]]}
  - id: l01-02
    kind: lift
    from: {module: 1, segment: [[3.01, 3.71], [3.99, 3.71]]}
    to: {module: 2, segment: [[3.01, 3.71], [3.99, 3.71]]}
)";
}

FixtureBuilding::~FixtureBuilding() {
  std::error_code ec;
  std::filesystem::remove_all(dir, ec);
}

}  // namespace floorcast::sim_world::testing

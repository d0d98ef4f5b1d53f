#pragma once
// A small building written in the test with the artifacts writers (grid.h5, navmesh.h5) and a
// building.yaml: module 0 and module 1 side by side on floor 0 (rooms of 5.4 x 3.45 m, joined by
// a 1.2 m door whose gap map-tools' outline seals with one column of cells on each side, as in
// the campus), module 2 on floor 1 above module 1; modules 1 and 2 share a lift whose shaft lies
// behind a 0.98 m door in module 1's (and 2's) upper wall.
//
//   module 0 (offset 0, 0)        module 1 (offset 6, 0)        module 2 (floor 1, offset 6, 0)
//   room x 0.25..5.70             room x 0.35..5.80             the same room and shaft
//   door x = 6.01, y 1.41..2.61   door x = 0.01, y 1.41..2.61
//                                 lift door y = 3.71, x 3.01..3.99, shaft above it
#include <filesystem>

namespace floorcast::sim_world::testing {

struct FixtureBuilding {
  std::filesystem::path dir;       // the fixture's root (removed by the destructor)
  std::filesystem::path floors;    // dir/floors (NN/grid.h5, NN/navmesh.h5)
  std::filesystem::path building;  // dir/building.yaml
  // lift_on_outline: modules 1 and 2 end at their upper wall (81 rows, no shaft), the lift door
  // is a gap through it, and the car stands beyond the grid.
  explicit FixtureBuilding(const std::string& name, bool lift_on_outline = false);
  ~FixtureBuilding();
  FixtureBuilding(const FixtureBuilding&) = delete;
  FixtureBuilding& operator=(const FixtureBuilding&) = delete;
};

}  // namespace floorcast::sim_world::testing

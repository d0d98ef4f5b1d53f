#pragma once
// A small building for the console's tests and its demo server: module 0, "Test hall" on
// floor 0, a 10 m x 6 m room at 5 cm with a 1 m pillar; module 1, "Upper room" on floor 1,
// 6 m x 4 m, its origin at (2, 1) m; a lift between them. Written as real grid.h5 files so the
// server reads what it reads in a run.
#include <filesystem>

#include "floorcast/artifacts/occupancy_grid.hpp"
#include "floorcast/console/site.hpp"

namespace floorcast::console::testing {

artifacts::OccupancyGrid fixture_grid(int module);  // 0 or 1
// Writes DIR/00/grid.h5 and DIR/01/grid.h5 and returns their site.
Site write_fixture_site(const std::filesystem::path& dir);

}  // namespace floorcast::console::testing

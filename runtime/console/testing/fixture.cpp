#include "fixture.hpp"

#include "floorcast/core/error.hpp"

namespace floorcast::console::testing {

artifacts::OccupancyGrid fixture_grid(int module) {
  using artifacts::Cell;
  const bool hall = module == 0;
  if (module != 0 && module != 1) core::fail("fixture: no module ", module);
  const core::GridGeometry g =
      hall ? core::GridGeometry(120, 200, 0.05) : core::GridGeometry(80, 120, 0.05, {2.0, 1.0});
  artifacts::OccupancyGrid grid(g, Cell::Free);
  for (int r = 0; r < g.rows(); ++r)
    for (int c = 0; c < g.cols(); ++c) {
      const bool border = r < 2 || c < 2 || r >= g.rows() - 2 || c >= g.cols() - 2;
      // The hall's pillar: 1 m square at (6..7, 2.5..3.5) m.
      const bool pillar = hall && c >= 120 && c < 140 && r >= 50 && r < 70;
      if (border || pillar) grid.set({r, c}, Cell::Occupied);
    }
  // Unknown beyond a corner of the upper room, as maps have outside the outer wall.
  if (!hall)
    for (int r = 0; r < 10; ++r)
      for (int c = 0; c < 10; ++c) grid.set({r, c}, Cell::Unknown);
  return grid;
}

Site write_fixture_site(const std::filesystem::path& dir) {
  std::vector<SiteModule> modules;
  const char* names[] = {"Test hall", "Upper room"};
  for (int id = 0; id < 2; ++id) {
    const auto file = dir / (id == 0 ? "00" : "01") / "grid.h5";
    std::filesystem::create_directories(file.parent_path());
    const auto grid = fixture_grid(id);
    artifacts::write_grid_file(file, grid, {"console fixture", "", "console test", id});
    modules.push_back({id, names[id], id, grid.geometry(), file});
  }
  std::vector<SitePortal> portals{
      {"lift-a", "lift", 0, 1, {9.9, 4.0}, {9.9, 5.0}, {7.9, 3.0}, {7.9, 4.0}}};
  return Site("console fixture", std::move(modules), std::move(portals));
}

}  // namespace floorcast::console::testing

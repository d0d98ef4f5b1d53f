#pragma once
// The building as the console shows it: per module its id, name, floor, grid geometry (the
// map frame the robot's positions are in) and where its occupancy grid is, plus the portals
// between modules (drawn on the maps). Read from a floors directory and its building.yaml, or
// from a bundle (docs/deployment.md: DIR/data/building.yaml, DIR/floors/NN/grid.h5).
#include <filesystem>
#include <string>
#include <vector>

#include "floorcast/core/geometry.hpp"
#include "floorcast/manifest/building.hpp"

namespace floorcast::console {

struct SiteModule {
  int id = -1;
  std::string name;
  int floor = 0;
  core::GridGeometry geometry;      // map frame: metres, origin at the grid's lower-left corner
  std::filesystem::path grid_file;  // its grid.h5, rendered by GET /api/map/N.png
};

struct SitePortal {
  std::string id;
  std::string kind;  // "door" | "lift"
  int module_a = -1, module_b = -1;
  core::Vec2 a0, a1;  // the passage in module_a's frame
  core::Vec2 b0, b1;  // and in module_b's
};

class Site {
 public:
  // Throws unless module ids are unique and every portal joins two of the modules.
  Site(std::string name, std::vector<SiteModule> modules, std::vector<SitePortal> portals = {});

  // Every module of `building` with FLOORS/NN/grid.h5 (read and checked; a missing or stale
  // grid is an error naming the file and `make floors`).
  static Site load(const std::filesystem::path& floors_dir, const manifest::Building& building);
  static Site load(const std::filesystem::path& floors_dir,
                   const std::filesystem::path& building_file);
  // DIR/floors and DIR/data/building.yaml of a bundle whose structure was verified (the
  // caller, `floorcast run --bundle`, verifies it once for every reader).
  static Site load_bundle(const std::filesystem::path& bundle_dir);

  const std::string& name() const { return name_; }
  const std::vector<SiteModule>& modules() const { return modules_; }
  const std::vector<SitePortal>& portals() const { return portals_; }
  const SiteModule* find(int id) const;  // nullptr when absent
  std::vector<int> floors() const;       // distinct, ascending

 private:
  std::string name_;
  std::vector<SiteModule> modules_;
  std::vector<SitePortal> portals_;
};

}  // namespace floorcast::console

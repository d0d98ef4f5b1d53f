#include "floorcast/console/site.hpp"

#include <algorithm>
#include <cstdio>
#include <set>

#include "floorcast/artifacts/navmesh.hpp"
#include "floorcast/artifacts/occupancy_grid.hpp"
#include "floorcast/core/error.hpp"

namespace floorcast::console {

Site::Site(std::string name, std::vector<SiteModule> modules, std::vector<SitePortal> portals)
    : name_(std::move(name)), modules_(std::move(modules)), portals_(std::move(portals)) {
  std::sort(modules_.begin(), modules_.end(),
            [](const SiteModule& a, const SiteModule& b) { return a.id < b.id; });
  for (std::size_t i = 1; i < modules_.size(); ++i)
    if (modules_[i].id == modules_[i - 1].id)
      core::fail("site '", name_, "': module id ", modules_[i].id, " appears twice");
  for (const auto& p : portals_)
    if (!find(p.module_a) || !find(p.module_b))
      core::fail("site '", name_, "': portal '", p.id, "' joins module ", p.module_a, " and ",
                 p.module_b, ", not both in the site");
}

Site Site::load(const std::filesystem::path& floors_dir, const manifest::Building& building) {
  std::vector<SiteModule> modules;
  for (const auto& m : building.modules) {
    char nn[16];
    std::snprintf(nn, sizeof nn, "%02d", m.id);
    const auto file = floors_dir / nn / "grid.h5";
    if (!std::filesystem::exists(file))
      core::fail(file.string(), ": no occupancy grid for module ", m.id,
                 " (make floors builds it)");
    // The whole grid is read once here, for its geometry and to refuse a broken file before
    // the console serves; the picture is drawn from it again on the first request.
    const auto grid = artifacts::read_grid_file(file);
    modules.push_back({m.id, m.name, m.floor, grid.grid.geometry(), file});
  }
  std::vector<SitePortal> portals;
  for (const auto& p : building.portals)
    portals.push_back({p.id, artifacts::to_string(p.kind), p.from.module, p.to.module, p.from.a,
                       p.from.b, p.to.a, p.to.b});
  return Site(building.name, std::move(modules), std::move(portals));
}

Site Site::load(const std::filesystem::path& floors_dir,
                const std::filesystem::path& building_file) {
  return load(floors_dir, manifest::load_building(building_file));
}

Site Site::load_bundle(const std::filesystem::path& bundle_dir) {
  return load(bundle_dir / "floors", bundle_dir / "data" / "building.yaml");
}

const SiteModule* Site::find(int id) const {
  for (const auto& m : modules_)
    if (m.id == id) return &m;
  return nullptr;
}

std::vector<int> Site::floors() const {
  std::set<int> f;
  for (const auto& m : modules_) f.insert(m.floor);
  return {f.begin(), f.end()};
}

}  // namespace floorcast::console

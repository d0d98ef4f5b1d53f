#pragma once
// The ray tables of the modules a run passes through, memory-mapped as it goes (issue 12):
// the current module's and the next one's on the route, never more. Each mapped module has
// its own MclLocalizer over the mapped table (artifacts::RayTableView over the mapping: no
// copy). At a door the particle cloud is carried into the next module's frame (carry_to,
// the ≤ 5 ms switch of docs/performance.md); after a lift the caller re-seeds it. The next
// module is opened in the background (prepare) while the robot drives the current one, so the
// switch itself only moves particles; the table left behind is unmapped in the background.
#include <atomic>
#include <filesystem>
#include <functional>
#include <future>
#include <memory>
#include <optional>
#include <vector>

#include "floorcast/artifacts/ray_table.hpp"
#include "floorcast/core/pose.hpp"
#include "floorcast/mcl/config.hpp"
#include "floorcast/robot/mcl_localizer.hpp"

namespace floorcast::robot {

// One module's map as the localizer sees it. Not movable: the localizer views the table.
struct ModuleMap {
  ModuleMap(int id, artifacts::RayTable mapped, const mcl::MclConfig& config, int bins)
      : module(id), table(std::move(mapped)), localizer(config, table.view(), bins) {}
  ModuleMap(const ModuleMap&) = delete;
  ModuleMap& operator=(const ModuleMap&) = delete;

  int module;
  artifacts::RayTable table;
  MclLocalizer localizer;
};

class ModuleTables {
 public:
  // How a module's table is found: floors_dir/NN/rays.h5 by default (table_path()).
  using PathOf = std::function<std::filesystem::path(int module)>;
  static PathOf floors_layout(std::filesystem::path floors_dir);

  ModuleTables(PathOf path_of, mcl::MclConfig config, int bins = 360);
  ~ModuleTables();  // waits for a background open
  ModuleTables(const ModuleTables&) = delete;
  ModuleTables& operator=(const ModuleTables&) = delete;

  bool has_current() const { return current_ != nullptr; }
  // Throws when there is none.
  ModuleMap& current();
  int current_module() const { return current_ ? current_->module : -1; }

  // Makes `module` current with an uninitialised cloud (the caller seeds it: start, global,
  // after a lift). Uses the prepared table when it is that module's; unmaps every other.
  ModuleMap& switch_to(int module);
  // Makes `module` current with the current cloud carried into its frame: each particle p
  // becomes frame_change ⊕ p (a door: the translation between the building offsets,
  // nav::RouteGraph::to_module_frame). Weights are kept; the new filter starts without an
  // odometry reference, so its next update takes the odometry it is given as the reference.
  ModuleMap& carry_to(int module, const core::Pose2& frame_change);
  // Opens `module` in the background (the next one on the route); no-op when it is current
  // or already prepared. A different pending module is dropped once it has opened. With
  // `entry` (the door the robot will come in by, in the module's frame), the table round it
  // (kWarmRadiusM) is read ahead too, still in the background: a compact table's tiles there
  // are decompressed, so the first update after the switch finds them in the cache
  // (RayTable::warm; docs/performance.md, the switch to a compact table).
  void prepare(int module, std::optional<core::Vec2> entry = std::nullopt);
  // The cloud carried through a door lies within a metre or so of it; a 64-cell tile at 5 cm is
  // 3.2 m: a disc of 2 m takes the 1 … 4 tiles (9 at a corner of four) it can reach.
  static constexpr double kWarmRadiusM = 2.0;
  // Tiles decompressed (or dense blocks verified) by the last prepare's read-ahead.
  std::size_t warmed_count() const { return warmed_; }
  bool prepared(int module) const { return next_module_ == module; }
  // Prepared and opened: switching to it waits for nothing.
  bool ready(int module) const;
  // Mapped tables (current + prepared, opened or being opened, + one being unmapped).
  int mapped_count() const;

 private:
  std::unique_ptr<ModuleMap> open(int module, std::optional<core::Vec2> entry = std::nullopt);
  std::unique_ptr<ModuleMap> take_prepared(int module);

  PathOf path_of_;
  mcl::MclConfig config_;
  int bins_;
  std::unique_ptr<ModuleMap> current_;
  int next_module_ = -1;
  std::atomic<std::size_t> warmed_{0};
  std::future<std::unique_ptr<ModuleMap>> next_;
  // The table left behind at a switch is unmapped (and its filter freed: tens of MiB) on a
  // background thread, so that the switch itself does not wait for the pages to be returned.
  std::future<void> retired_;
  void retire(std::unique_ptr<ModuleMap> old);
  std::vector<core::Pose2> poses_;  // the carried cloud, sized for the filter's capacity
  std::vector<double> weights_;
};

}  // namespace floorcast::robot

#include "floorcast/robot/module_tables.hpp"

#include <cstdio>
#include <utility>

#include "floorcast/artifacts/mapping_fault.hpp"
#include "floorcast/artifacts/occupancy_grid.hpp"
#include "floorcast/core/error.hpp"
#include "floorcast/io/signals.hpp"

namespace floorcast::robot {

ModuleTables::PathOf ModuleTables::floors_layout(std::filesystem::path floors_dir) {
  return [dir = std::move(floors_dir)](int module) {
    char name[16];
    std::snprintf(name, sizeof name, "%02d", module);
    return dir / name / "rays.h5";
  };
}

ModuleTables::ModuleTables(PathOf path_of, mcl::MclConfig config, int bins)
    : path_of_(std::move(path_of)),
      config_(std::move(config)),
      bins_(bins),
      poses_(std::size_t(config_.capacity())),
      weights_(std::size_t(config_.capacity())) {
  config_.validate();
  // A table truncated under its mapping ends the process (mapping_fault.hpp): first the stop
  // flag, on which the Roomba driver's I/O thread stops the motors.
  artifacts::set_mapping_fault_hook(&io::request_stop);
}

ModuleTables::~ModuleTables() {
  if (next_.valid()) next_.wait();
  if (retired_.valid()) retired_.wait();
}

void ModuleTables::retire(std::unique_ptr<ModuleMap> old) {
  if (!old) return;
  if (retired_.valid()) retired_.wait();
  std::shared_ptr<ModuleMap> doomed(std::move(old));
  retired_ = std::async(std::launch::async, [doomed]() mutable { doomed.reset(); });
}

ModuleMap& ModuleTables::current() {
  if (!current_) core::fail("module tables: no module is current yet");
  return *current_;
}

std::unique_ptr<ModuleMap> ModuleTables::open(int module, std::optional<core::Vec2> entry) {
  const std::filesystem::path path = path_of_(module);
  // The grid beside the table (build/floors/NN, a bundle's floors/NN) is the one it must have
  // been cast from: its verified content hash is the table's expected grid_sha256.
  artifacts::RayTableExpectation expect;
  const std::filesystem::path grid = path.parent_path() / "grid.h5";
  std::error_code ec;
  if (std::filesystem::exists(grid, ec))
    expect.grid_sha256 = artifacts::read_grid_file(grid).grid_sha256;
  artifacts::RayTable table = artifacts::RayTable::open(path, expect);
  if (table.meta().module >= 0 && table.meta().module != module)
    core::fail(path.string(), ": the table is module ", table.meta().module, "'s, expected ",
               module);
  // A compact table whose tiles all fit the cache is decompressed here, off the cycle (open()
  // runs on the background thread of prepare(), or before the loop starts): otherwise every
  // first touch decompresses in the cycle that makes it, and a cloud that spreads (augmented
  // MCL's injection while a kidnapped robot is still believed tracked, a global localization)
  // touched new tiles for several updates in a row, 0.3-0.9 s each on campus module 01 in
  // `make demo KIDNAP=1`. Otherwise the tiles round the entry door are read ahead.
  if (const artifacts::TileCache* tiles = table.view().tiles(); tiles && tiles->holds_all())
    tiles->verify_all();
  else if (entry)
    warmed_ = table.warm(*entry, kWarmRadiusM);
  return std::make_unique<ModuleMap>(module, std::move(table), config_, bins_);
}

std::unique_ptr<ModuleMap> ModuleTables::take_prepared(int module) {
  std::unique_ptr<ModuleMap> map;
  if (next_.valid()) {
    if (next_module_ == module) {
      map = next_.get();  // rethrows the open's error
    } else {
      try {
        next_.get();  // another module's: dropped, and so is its error
      } catch (const std::exception&) {
      }
    }
  }
  next_module_ = -1;
  return map ? std::move(map) : open(module);
}

ModuleMap& ModuleTables::switch_to(int module) {
  if (current_ && current_->module == module) return *current_;
  std::unique_ptr<ModuleMap> map = take_prepared(module);
  retire(std::exchange(current_, std::move(map)));
  return *current_;
}

ModuleMap& ModuleTables::carry_to(int module, const core::Pose2& frame_change) {
  if (!current_) core::fail("module tables: nothing to carry into module ", module);
  if (current_->module == module) core::fail("module tables: module ", module, " is current");
  std::unique_ptr<ModuleMap> to = take_prepared(module);
  const mcl::ParticleFilter& from = current_->localizer.filter();
  const int n = from.size();
  for (int i = 0; i < n; ++i) {
    poses_[std::size_t(i)] = frame_change.compose(from.particle(i));
    weights_[std::size_t(i)] = from.weight(i);
  }
  mcl::ParticleFilter& f = to->localizer.filter();
  // init_gaussian first: it clears the new filter's odometry reference and recovery averages,
  // which set_particles keeps (a filter is built once per mapping, so there are none yet, but
  // the contract should not depend on that).
  f.init_gaussian(poses_[0], Eigen::Matrix3d::Identity() * 1e-6);
  f.set_particles({poses_.data(), std::size_t(n)}, {weights_.data(), std::size_t(n)});
  retire(std::exchange(current_, std::move(to)));
  return *current_;
}

void ModuleTables::prepare(int module, std::optional<core::Vec2> entry) {
  if ((current_ && current_->module == module) || next_module_ == module) return;
  if (next_.valid()) {
    try {
      next_.get();  // a different pending module is dropped, and so is its error
    } catch (const std::exception&) {
    }
  }
  next_module_ = module;
  warmed_ = 0;
  next_ = std::async(std::launch::async, [this, module, entry] { return open(module, entry); });
}

bool ModuleTables::ready(int module) const {
  return next_module_ == module && next_.valid() &&
         next_.wait_for(std::chrono::seconds(0)) == std::future_status::ready;
}

int ModuleTables::mapped_count() const {
  const bool retiring =
      retired_.valid() && retired_.wait_for(std::chrono::seconds(0)) != std::future_status::ready;
  return (current_ ? 1 : 0) + (next_.valid() ? 1 : 0) + (retiring ? 1 : 0);
}

}  // namespace floorcast::robot

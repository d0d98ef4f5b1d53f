#pragma once
// Internal: the outputs of one map-tools command, committed together or not at all. Each file is
// written to its own temporary beside the target (floorcast/core/atomic_file.hpp); only when
// every one has been written are they renamed, in order. A failure while writing (a full disk, a
// refused value) leaves every target as it was and removes every temporary, so a directory never
// holds a grid.h5 without the grid.yaml and preview.png of the same run. (The renames themselves
// are not one atomic step; they follow writes that succeeded, on one file system.)
#include <filesystem>
#include <functional>
#include <memory>
#include <string_view>
#include <vector>

#include "floorcast/core/atomic_file.hpp"

namespace floorcast::maptools {

class OutputSet {
 public:
  // Writes one output now, to a temporary that write() gets as its argument.
  void add(const std::filesystem::path& target,
           const std::function<void(const std::filesystem::path&)>& write) {
    files_.push_back(std::make_unique<core::AtomicFile>(target));
    write(files_.back()->temp_path());
  }
  void add_bytes(const std::filesystem::path& target, std::string_view bytes) {
    add(target, [&](const std::filesystem::path& tmp) { core::write_file_atomically(tmp, bytes); });
  }
  // Renames every temporary over its target.
  void commit() {
    for (auto& f : files_) f->commit();
    files_.clear();
  }

 private:
  std::vector<std::unique_ptr<core::AtomicFile>> files_;  // destructors remove what is left
};

}  // namespace floorcast::maptools

#pragma once
// floorcast-sim's files (docs/simulator.md "Files"): CSVs written as they go under a temporary
// name beside the target (so a crash leaves what was flushed) and renamed onto it at the end
// (so a reader never sees a half file under the real name); the true trajectory as a picture.
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "floorcast/core/atomic_file.hpp"
#include "floorcast/core/geometry.hpp"
#include "floorcast/sim_world/building_map.hpp"

namespace floorcast::sim_world {

class CsvLog {
 public:
  CsvLog(std::filesystem::path target, const std::string& header);
  void row(const std::string& line);  // one line, without the newline
  void flush();
  // Flushes, fsyncs and renames the temporary file onto the target.
  void commit();
  const std::filesystem::path& temp_path() const { return file_.temp_path(); }

 private:
  core::AtomicFile file_;
  std::ofstream out_;
};

// The module's grid (free white, walls black, unknown grey), its doors (blue) and lift cars
// (red), the true track (purple), its start (green) and end (red), the bumps (orange).
void draw_truth(const ModuleMap& module, const std::vector<core::Vec2>& track,
                const std::vector<core::Vec2>& bumps, const std::filesystem::path& png);

}  // namespace floorcast::sim_world

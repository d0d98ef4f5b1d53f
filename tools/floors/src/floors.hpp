#pragma once
// The C++ half of `make floors` (pipeline/floors.mk): reads building.yaml with the manifest
// library, so that make need not parse YAML, and reads the artifacts for the summary table.
#include <filesystem>
#include <string>
#include <vector>

#include "floorcast/manifest/building.hpp"

namespace floorcast::floors {

// The build directory name of a module: "03" (two digits at least).
std::string module_dir_name(int id);

// A module's parameters in canonical text: every effective value of its building.yaml entry
// (defaults applied), the building-wide values it is built with (robot radius, clearance) and
// the portals it stores. Its stamp file changes exactly when this text does, so editing one
// module's entry (or a portal) rebuilds that module only.
std::string module_parameters(const manifest::Building& b, int id);

// The make fragment for the modules of `b`: FLOORS_ALL (directory names), and per module its id,
// name and source files (absolute), plus FLOORS_NN_<id> mapping "3" and "03" to "03".
std::string make_fragment(const manifest::Building& b);

// Writes `text` to `path` unless the file already holds exactly that (keeping its mtime, which
// is what make compares). Returns true when it wrote.
bool write_if_changed(const std::filesystem::path& path, const std::string& text);

// Writes out_dir/.plan.mk and out_dir/NN/module.params for every module (the latter only when
// changed). Returns the number of parameter stamps that changed.
int write_plan(const std::filesystem::path& building_yaml, const std::filesystem::path& out_dir);

// One module's figures for the summary table, read from its artifacts.
struct ModuleStats {
  int rows = 0, cols = 0;
  double resolution_m = 0;
  double free_percent = 0;
  int polygons = -1, holes = 0, triangles = 0;  // -1: no navmesh.h5 (module without walls)
  std::uintmax_t table_bytes = 0;               // rays.h5 on disk
  std::string encoding;
};
// Reads dir/grid.h5, dir/navmesh.h5 (if present) and dir/rays.h5, each validated by its reader.
ModuleStats read_stats(const std::filesystem::path& dir);
// "rows cols resolution free% polygons holes triangles table_bytes encoding", one line.
std::string format_stats(const ModuleStats& s);

}  // namespace floorcast::floors

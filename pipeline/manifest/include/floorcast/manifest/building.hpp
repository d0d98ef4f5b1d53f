#pragma once
// The building manifest (data/building.yaml): modules with their sources and scale, and the
// portals between them. Format: docs/formats.md#buildingyaml. Unknown keys and bad values are
// errors naming the file, line and key.
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "floorcast/artifacts/navmesh.hpp"
#include "floorcast/core/geometry.hpp"
#include "floorcast/core/ink_colour.hpp"

namespace floorcast::manifest {

enum class LengthUnit { Millimetre, Centimetre, Metre };
double metres_per(LengthUnit u);
const char* to_string(LengthUnit u);  // "mm" | "cm" | "m"

struct ModuleSpec {
  int id = -1;
  std::string name;
  std::filesystem::path plan;                     // CAD print (PNG/BMP/PGM), absolute
  std::optional<std::filesystem::path> walls;     // polyline CSV, absolute
  std::optional<std::filesystem::path> boundary;  // optional CSV ring closing the outline
  double pixel_size_m = 0.01;                     // metres per pixel of the print
  double resolution_m = 0.05;                     // grid cell size
  LengthUnit csv_units = LengthUnit::Metre;
  std::optional<core::Vec2> origin_m;  // print pixel (lower-left of drawing) -> map frame override
  core::Vec2 building_offset_m;        // where this module's map frame sits in the building frame
  int floor = 0;
  std::vector<core::Vec2> seeds;  // free-space seed points, map frame, metres
  double gap_close_m = 0.05;      // breaks up to this length in polylines are closed
  // A coloured (architect's) print: `ink: "#1e3ca0"` (a list: walls in several colours) or
  // `ink: auto`; empty and not auto = every non-white colour is ink (map-tools grid --ink).
  std::vector<core::InkColour> ink;
  bool ink_auto = false;
  double ink_tolerance = 48;  // RGB distance (--ink-tolerance)
};

struct PortalEnd {
  int module = -1;
  core::Vec2 a, b;  // the passage as a segment in that module's map frame
};

struct PortalSpec {
  std::string id;
  artifacts::PortalKind kind = artifacts::PortalKind::Door;
  PortalEnd from, to;  // usable both ways
};

struct Building {
  std::string name;
  std::filesystem::path file;    // the manifest itself
  double robot_radius_m = 0.17;  // Roomba 500/600: 0.34 m diameter
  double clearance_m = 0.03;     // margin added to the radius when eroding free space
  std::vector<ModuleSpec> modules;
  std::vector<PortalSpec> portals;

  const ModuleSpec& module(int id) const;  // throws naming the id if absent
  // The portals touching module `id`, seen from it (a = this module's segment).
  std::vector<artifacts::Portal> portals_of(int id) const;
};

// Parses and validates; relative paths are resolved against the manifest's directory and must
// exist.
Building load_building(const std::filesystem::path& path);

}  // namespace floorcast::manifest

#pragma once
// The campus model: modules built from a corridor spine and zones of rooms on either side,
// doors between neighbouring modules and lifts between floors. Coordinates here are the
// module's "geometry frame" (the building outline's outer face runs from (0, 0) to (W, H));
// the map frame adds the stroke's half width so that the print's drawing starts at (0, 0).
#include <cstdint>
#include <string>
#include <vector>

#include "shapes.hpp"

namespace floorcast::campus {

enum class CsvForm { Plain, Keyed };

// An opening cut into a wall: the wall spans [lo, hi] across its length (y for a horizontal
// wall, x for a vertical one), the opening [a, b] along it. Geometry frame, metres.
struct Opening {
  bool horizontal = true;
  double lo = 0, hi = 0, a = 0, b = 0;
};

struct ModuleDesign {
  int id = 0;
  std::string name;
  int floor = 0;
  double width_m = 0, height_m = 0;
  core::Vec2 building_offset_m;   // geometry frame origin in the building frame
  std::vector<Rect> walls;        // wall solids (union traced exactly)
  std::vector<BulgeRing> curved;  // free-standing curved obstacles (pillars, bands)
  std::vector<core::Vec2> seeds;  // geometry frame
  std::vector<Opening> openings;  // doorways and passages (the print shows gaps)
  // Print and export style: how the module's "CAD export" was made.
  CsvForm form = CsvForm::Plain;
  std::string csv_units = "m";  // mm | cm | m
  bool csv_header = true;
  bool csv_z = false;
  bool repeat_first = false;            // plain form: closing vertex repeated
  int margin_px[4] = {60, 60, 60, 60};  // left, top, right, bottom
};

struct PortalDesign {
  std::string id;
  std::string kind;  // door | lift
  int from = 0, to = 0;
  core::Vec2 from_a, from_b, to_a, to_b;  // geometry frames of the two modules
};

struct CampusDesign {
  std::string name;
  std::vector<ModuleDesign> modules;
  std::vector<PortalDesign> portals;
};

// The 15-module campus (three floors of five modules).
CampusDesign make_campus();
// Two small rooms with a door between them: the pipeline tests' fixture.
CampusDesign make_tiny();
// Three rooms, a door and a lift between two floors: the robot tests' fixture.
CampusDesign make_lift();

// Half the print's stroke width: the map frame is the geometry frame shifted by this, so the
// outline's outer stroke edge is the drawing's lower-left corner (0, 0).
inline constexpr double kStrokeHalfWidthM = 0.01;
inline core::Vec2 to_map(core::Vec2 g) {
  return {g.x + kStrokeHalfWidthM, g.y + kStrokeHalfWidthM};
}

}  // namespace floorcast::campus

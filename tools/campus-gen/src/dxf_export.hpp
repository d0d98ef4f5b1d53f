#pragma once
// The module as an architect's DXF drawing (ASCII, $INSUNITS = the module's csv_units): walls
// and pillars on A-WALL (closed polylines, LINE pieces, blocks inserted scaled, rotated,
// mirrored and nested, circles, bulged polylines, LINE and ARC pieces), the outline on A-AREA,
// rooms on A-ZONE, door symbols on A-DOOR, furniture on A-FURN (polylines, circles, ellipses),
// text, a layer that is off and one that is frozen. map-tools reads it back (`grid --dxf`),
// and its tests compare the result with the print's and the CSV's (docs/campus.md).
#include <string>

#include "campus.hpp"

namespace floorcast::campus {

inline constexpr const char* kWallLayer = "A-WALL";
inline constexpr const char* kOutlineLayer = "A-AREA";
inline constexpr const char* kZoneLayer = "A-ZONE";
inline constexpr const char* kDoorLayer = "A-DOOR";
inline constexpr const char* kFurnitureLayer = "A-FURN";

std::string module_dxf(const ModuleDesign& m, const RectilinearPlan& plan);

}  // namespace floorcast::campus

#pragma once
// Polyline corner exports from CAD (the appendices' PTexp script and its kin), in two forms:
//  plain: rows "x,y" or "x,y,z", an optional header, one polyline per file or polylines
//         separated by blank lines (ids 1, 2, ... in file order);
//  keyed: a header "polyline,x,y[,z][,bulge]" (any column order), rows of one polyline sharing
//         its id; bulge in the DXF convention (tan of a quarter of the included angle, positive
//         counter-clockwise) for an arc from that vertex to the next.
// Fields are separated by ',' or ';'. A number may carry a unit suffix (mm, cm, m); one file uses
// one unit. Format: docs/map-preparation.md#polyline-csv.
#include <filesystem>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "floorcast/core/geometry.hpp"

namespace floorcast::maptools {

struct Polyline {
  std::string id;
  std::vector<core::Vec2> points;  // metres, map frame
  std::vector<double> bulges;      // one per point (0 = straight segment to the next point)
  std::vector<int> lines;          // source line of each point (1-based)
};

struct PolylineCsv {
  std::vector<Polyline> polylines;
  bool keyed = false;
  std::string unit;  // the unit the numbers were read in ("mm", "cm", "m")
};

// `default_unit` applies to numbers without a suffix. If `unit_is_explicit` (--units given),
// a suffix that disagrees with it is an error. Errors name the file, the line and the field.
PolylineCsv parse_polyline_csv(std::string_view text, const std::string& name,
                               std::string_view default_unit, bool unit_is_explicit = false);
PolylineCsv read_polyline_csv(const std::filesystem::path& path, std::string_view default_unit,
                              bool unit_is_explicit = false);

// Writes polylines in keyed form (polyline,x,y) with metres: what `map-tools fit` outputs.
std::string format_polyline_csv(const std::vector<Polyline>& polylines);

}  // namespace floorcast::maptools

#pragma once
// Lengths and angles typed by users, one convention for every tool (docs/conventions.md):
// a number with an optional unit; a bare number is in the SI unit, metres or radians.
//   lengths: "5cm", "50mm", "0.05" (metres), "12m", "1.5 m"
//   angles:  "90deg", "-20 deg", "1.5708" (radians), "0.5rad"
// YAML configuration keys carry their unit in the name instead (mount_yaw_deg, max_range_m) and
// take bare numbers in that unit.
#include <string_view>

namespace floorcast::core {

// Parses a length to metres. Throws floorcast::core::Error naming `what` (e.g. "--res") unless the
// text is a finite number with an optional unit mm, cm or m.
double parse_length_m(std::string_view text, std::string_view what);

// Metres per unit for "mm", "cm", "m"; throws naming `what` otherwise.
double unit_scale_m(std::string_view unit, std::string_view what);

// Parses an angle to radians. Throws floorcast::core::Error naming `what` unless the text is a
// finite number with an optional unit rad or deg (a bare number is in radians).
double parse_angle_rad(std::string_view text, std::string_view what);

// Radians per unit for "rad", "deg"; throws naming `what` otherwise.
double unit_scale_rad(std::string_view unit, std::string_view what);

}  // namespace floorcast::core

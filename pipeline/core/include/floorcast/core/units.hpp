#pragma once
// Lengths and angles typed by users, one convention for every tool (docs/conventions.md):
// a number with an optional unit; a bare number is in the SI unit, metres or radians.
//   lengths: "5cm", "50mm", "0.05" (metres), "12m", "1.5 m"
//   angles:  "90deg", "-20 deg", "1.5708" (radians), "0.5rad"
// Configuration keys carry their unit in the name (mount_yaw_deg, max_range_m): a bare number is
// in that unit, and a value with a unit of the same kind is converted (parse_in_unit).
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

// The unit a configuration key's name carries: "m" for *_m, "deg" for *_deg, "rad" for *_rad,
// "s" for *_s, "m/s" for *_mps, "rad/s" for *_radps; "" for any other key (a count, a share, a
// rate per metre such as lambda_short_per_m, which is not a length).
std::string_view unit_of_key(std::string_view key);

// A value for a key in `key_unit` (unit_of_key, or a key's documented unit), the one rule for
// --set overrides and YAML values (docs/conventions.md "Configuration keys"): a bare number is
// in the key's unit; a number with a unit of the same kind is converted to it:
//   length m (mm, cm, m), angle deg or rad (deg, rad), duration s (ms, s),
//   speed m/s (mm/s, cm/s, m/s), turn rate rad/s (deg/s, rad/s).
// A unit of another kind (run.jump_m=30deg), an unknown unit, or any unit on a key whose unit is
// none of these (a count, a share) is refused: floorcast::core::Error naming `what` (the key as
// the user spelt it) and the text.
double parse_in_unit(std::string_view text, std::string_view key_unit, std::string_view what);

}  // namespace floorcast::core

#pragma once
// Lengths typed by users: "5cm", "50mm", "0.05" (metres), "12m", "1.5 m".
#include <string_view>

namespace floorcast::core {

// Parses a length to metres. Throws floorcast::core::Error naming `what` (e.g. "--res") unless the
// text is a finite number with an optional unit mm, cm or m.
double parse_length_m(std::string_view text, std::string_view what);

// Metres per unit for "mm", "cm", "m"; throws naming `what` otherwise.
double unit_scale_m(std::string_view unit, std::string_view what);

}  // namespace floorcast::core

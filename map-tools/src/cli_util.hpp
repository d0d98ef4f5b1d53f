#pragma once
// Internal: the one option form of map-tools that is not a plain number list (those parse with
// floorcast/core/parse.hpp): "x,y" lengths, each part with an optional unit ("1.5m,300cm").
#include <string>

#include "floorcast/core/error.hpp"
#include "floorcast/core/geometry.hpp"
#include "floorcast/core/units.hpp"
#include "floorcast/manifest/building.hpp"

namespace floorcast::maptools::cli {

// "x,y" in metres (each part may carry a unit: "1.5m,300cm").
inline core::Vec2 parse_length_point(const std::string& text, const std::string& what) {
  const auto comma = text.find(',');
  if (comma == std::string::npos) core::fail(what, ": '", text, "' is not a point: expected x,y");
  return {core::parse_length_m(text.substr(0, comma), what),
          core::parse_length_m(text.substr(comma + 1), what)};
}

// CSV units for --units: mm, cm or m (floorcast::core::unit_scale_m names the option on error).
inline manifest::LengthUnit length_unit(const std::string& text, const std::string& what) {
  const double scale = core::unit_scale_m(text, what);
  return scale == 0.001  ? manifest::LengthUnit::Millimetre
         : scale == 0.01 ? manifest::LengthUnit::Centimetre
                         : manifest::LengthUnit::Metre;
}

}  // namespace floorcast::maptools::cli

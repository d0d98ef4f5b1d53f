#pragma once
// Small parsers shared by the subcommands: "x,y" points and building/module selection.
#include <optional>
#include <string>

#include "floorcast/core/error.hpp"
#include "floorcast/core/geometry.hpp"
#include "floorcast/core/units.hpp"

namespace floorcast::cli {

// "x,y" in metres (each part may carry a unit: "1.5m,300cm").
inline Vec2 parse_point(const std::string& text, const std::string& what) {
  const auto comma = text.find(',');
  if (comma == std::string::npos) fail(what, ": '", text, "' is not a point: expected x,y");
  return {parse_length_m(text.substr(0, comma), what),
          parse_length_m(text.substr(comma + 1), what)};
}

}  // namespace floorcast::cli

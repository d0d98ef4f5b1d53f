#pragma once
// The one parser for the comma-separated values users type on command lines: "x,y",
// "x,y,theta", "3:1.5,2.0", "0.1,0.1,10". Every tool uses these, so the error messages read
// the same everywhere: they name the option, the text and the element that is wrong.
#include <string_view>
#include <vector>

#include "floorcast/core/geometry.hpp"
#include "floorcast/core/pose.hpp"

namespace floorcast::core {

// Splits on commas and parses each element as a finite number (surrounding spaces allowed).
// Throws floorcast::core::Error naming `what` unless there are between min_count and max_count
// elements.
std::vector<double> parse_number_list(std::string_view text, std::string_view what,
                                      std::size_t min_count, std::size_t max_count);
// "x,y" in metres.
Vec2 parse_point(std::string_view text, std::string_view what);
// "x,y,theta" in metres and radians.
Pose2 parse_pose(std::string_view text, std::string_view what);

}  // namespace floorcast::core

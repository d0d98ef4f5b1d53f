#pragma once
// The one parser for the comma-separated values users type on command lines: "x,y",
// "x,y,theta", "3:1.5,2.0", "0.1,0.1,10deg". Every tool uses these, so the error messages read
// the same everywhere: they name the option, the text and the element that is wrong.
//
// Points and poses follow the unit convention of units.hpp (docs/conventions.md): every length
// may carry mm, cm or m and every angle deg or rad; a bare number is in metres or radians.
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
// Splits on commas into between min_count and max_count trimmed, non-empty elements; throws
// naming `what` otherwise.
std::vector<std::string_view> split_list(std::string_view text, std::string_view what,
                                         std::size_t min_count, std::size_t max_count);
// "x,y": two lengths, in metres. Where a point may lie is the caller's to check against its map:
// the map's extent says more than a fixed bound.
Vec2 parse_point(std::string_view text, std::string_view what);
// "x,y,theta": two lengths and an angle, in metres and radians; theta within limits::kHeading
// (a heading of -20 is refused with the hint that -20deg was meant).
Pose2 parse_pose(std::string_view text, std::string_view what);

// The standard deviations of a pose, "sx,sy,stheta": lengths within limits::kFloorLength and an
// angle within limits::kHeadingSigma.
struct PoseSigma {
  double x_m = 0, y_m = 0, theta_rad = 0;
};
PoseSigma parse_pose_sigma(std::string_view text, std::string_view what);

}  // namespace floorcast::core

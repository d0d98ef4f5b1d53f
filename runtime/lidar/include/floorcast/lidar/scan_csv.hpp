#pragma once
// Revolutions as CSV for people and plots: `scan,angle_deg,range_m,quality`, one row per beam,
// the revolutions one after another (scan counts from 0). angle_deg is the bearing in the
// counter-clockwise LIDAR frame (docs/frames.md), in [-180, 180); range_m 0 is no return.
#include <filesystem>
#include <string>
#include <vector>

#include "floorcast/io/scan.hpp"

namespace floorcast::lidar {

std::string scans_to_csv(const std::vector<io::Scan>& scans);
// Written atomically (floorcast/core/atomic_file.hpp).
void write_scans_csv(const std::filesystem::path& path, const std::vector<io::Scan>& scans);

}  // namespace floorcast::lidar

#pragma once
// The ROS map_server pair: an image (PGM, PNG, BMP) and a YAML file with its metadata
// (image, resolution, origin [x, y, yaw], negate, occupied_thresh, free_thresh, mode).
// Reading reproduces map_server's image loader (ros-planning/navigation, map_server/src/
// image_loader.cpp) value for value; writing produces what map_saver writes (trinary PGM:
// 254 free, 0 occupied, 205 unknown), which map_server loads back to the same cells.
// Format and conventions: docs/ros-maps.md.
#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include "floorcast/artifacts/occupancy_grid.hpp"

namespace floorcast::rosmap {

// map_server's MapMode: how a pixel's occupancy becomes a cell value.
//  Trinary: occ > occupied_thresh -> 100, occ < free_thresh -> 0, else -1 (unknown).
//  Scale:   as trinary at the ends; in between 1 + 98 * (occ - free) / (occupied - free),
//           truncated; a fully transparent pixel (alpha 0) is -1.
//  Raw:     the (negated) mean colour value itself, 0..255, stored as int8 like map_server.
enum class RosMapMode { Trinary, Scale, Raw };
const char* to_string(RosMapMode m);  // "trinary" | "scale" | "raw"
RosMapMode ros_map_mode_from_string(const std::string& s, const std::string& what);

struct RosMapMetadata {
  std::filesystem::path image;  // resolved against the YAML file's directory when read
  double resolution_m = 0.05;
  double origin_x_m = 0.0;  // map frame position of the image's lower-left pixel corner
  double origin_y_m = 0.0;
  double origin_yaw_rad = 0.0;
  bool negate = false;
  double occupied_thresh = 0.65;
  double free_thresh = 0.196;
  RosMapMode mode = RosMapMode::Trinary;

  // Throws unless resolution > 0, everything finite, 0 <= free_thresh <= occupied_thresh <= 1.
  void validate(const std::string& where) const;
};

// A decoded map in nav_msgs/artifacts::OccupancyGrid layout: row-major, row 0 = the image's bottom
// row.
struct RosMap {
  RosMapMetadata meta;
  int width = 0;
  int height = 0;
  std::vector<std::int8_t> data;
  std::int8_t at(int row, int col) const {
    return data[std::size_t(row) * std::size_t(width) + std::size_t(col)];
  }
};

// Parses a map_server YAML file. Unknown keys, missing required keys (image, resolution, origin,
// negate, occupied_thresh, free_thresh), wrong types and out-of-range values are errors naming
// the file, the line and the key.
RosMapMetadata read_ros_map_yaml(const std::filesystem::path& yaml_path);

// map_server's loadMapFromFile: decodes `meta.image` and applies meta's thresholds. The pixel
// rule (image_loader.cpp): colour = mean of the colour channels (alpha excluded); if negate,
// colour = 255 - colour; occ = (255 - colour) / 255; then the mode's rule above.
RosMap load_ros_map_image(const RosMapMetadata& meta);

// read_ros_map_yaml + load_ros_map_image.
RosMap load_ros_map(const std::filesystem::path& yaml_path);

// 100 -> Occupied, 0 -> Free, anything else -> Unknown; geometry from resolution and origin.
// Our map frame has no rotation: a non-zero yaw is refused unless ignore_yaw, in which case the
// image axes are taken as the map frame's axes.
artifacts::OccupancyGrid to_occupancy_grid(const RosMap& map, bool ignore_yaw = false);

// Writes the grid as a map_saver trinary pair: image (.pgm -> binary P5, .png -> 8-bit gray) with
// 254 free, 0 occupied, 205 unknown, top image row = top grid row; YAML naming the image by its
// file name, resolution, origin [x, y, 0], negate 0, occupied_thresh 0.65, free_thresh 0.196,
// mode trinary. Both files are written atomically.
void write_ros_map(const artifacts::OccupancyGrid& grid, const std::filesystem::path& image_path,
                   const std::filesystem::path& yaml_path);

// write_ros_map's two files as bytes (the YAML names image_path's file name), for a caller that
// commits them together with other outputs.
struct RosMapFiles {
  std::string image, yaml;
};
RosMapFiles encode_ros_map(const artifacts::OccupancyGrid& grid,
                           const std::filesystem::path& image_path);

}  // namespace floorcast::rosmap

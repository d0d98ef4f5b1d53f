// libFuzzer target: the ROS map_server YAML reader (rosmap::read_ros_map_yaml) on arbitrary
// text, then, for metadata it accepts, the image load with its thresholds and the conversion
// to an occupancy grid. The scratch directory holds two small images the YAML may name
// (map.pgm, map.png); other image paths are not followed (the harness must not read the
// machine's files). Refusals are floorcast::core::Error.
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <string>

#include "floorcast/core/error.hpp"
#include "floorcast/rosmap/ros_map.hpp"
#include "fuzz_files.hpp"

namespace {

// A 4 x 3 binary PGM (black, mid grey, white cells) and the same as an 8-bit gray PNG.
const std::string kPgm = std::string("P5\n4 3\n255\n") + std::string("\x00\x80\xff\xcd", 4) +
                         std::string("\xff\xff\x00\x00", 4) + std::string("\x10\x20\xfe\xff", 4);
const std::string kPng(
    "\x89\x50\x4e\x47\x0d\x0a\x1a\x0a\x00\x00\x00\x0d\x49\x48\x44\x52\x00\x00\x00\x04"
    "\x00\x00\x00\x03\x08\x00\x00\x00\x00\x91\x9f\xf1\x1a\x00\x00\x00\x17\x49\x44\x41"
    "\x54\x78\xda\x63\x60\x68\xf8\x7f\x96\xe1\xff\x7f\x06\x06\x06\x01\x85\x7f\xff\x01"
    "\x2f\xdc\x06\x78\xa1\xa6\x64\x7b\x00\x00\x00\x00\x49\x45\x4e\x44\xae\x42\x60\x82",
    80);

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace floorcast;
  static const bool images = [] {
    fuzz::write_scratch("map.pgm", kPgm);
    fuzz::write_scratch("map.png", kPng);
    return true;
  }();
  (void)images;
  const auto yaml = fuzz::write_scratch("map.yaml", fuzz::as_text(data, size));
  rosmap::RosMapMetadata meta;
  try {
    meta = rosmap::read_ros_map_yaml(yaml);
  } catch (const core::Error&) {
    return 0;
  }
  const auto name = meta.image.filename();
  if (meta.image.parent_path() != fuzz::scratch() || (name != "map.pgm" && name != "map.png"))
    return 0;
  try {
    const rosmap::RosMap map = rosmap::load_ros_map_image(meta);
    if (map.width != 4 || map.height != 3 || map.data.size() != 12) std::abort();
    rosmap::to_occupancy_grid(map, /*ignore_yaw=*/true);
    rosmap::to_occupancy_grid(map);
  } catch (const core::Error&) {
  }
  return 0;
}

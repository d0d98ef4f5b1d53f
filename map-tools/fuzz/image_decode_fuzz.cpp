// libFuzzer target: the raster decode path of `map-tools grid` (plan_grid::decode_darkness:
// rosmap::probe_image_header, then OpenCV through rosmap::decode_image_checked, then the
// darkness conversion) on arbitrary bytes. Refusals are floorcast::core::Error; an accepted
// image has the size its header declares, within kMaxImagePixels.
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <string>

#include "floorcast/core/error.hpp"
#include "floorcast/rosmap/image_header.hpp"
#include "plan_grid/steps.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace floorcast;
  const std::string bytes(reinterpret_cast<const char*>(data), size);
  // Small images only, so a run spends its time on headers and decoders, not on allocating
  // the (legal) 2^28-pixel maximum: the limit itself is the reader's and is tested there.
  constexpr std::size_t kFuzzMaxPixels = std::size_t{1} << 20;
  rosmap::ImageHeader header;
  try {
    header = rosmap::probe_image_header(bytes, "fuzz.img", kFuzzMaxPixels);
  } catch (const core::Error&) {
    return 0;
  }
  if (header.width <= 0 || header.height <= 0 ||
      std::size_t(header.width) * std::size_t(header.height) > kFuzzMaxPixels)
    std::abort();
  try {
    const maptools::plan_grid::Darkness d = maptools::plan_grid::decode_darkness(bytes, "fuzz.img");
    if (d.mat.cols != header.width || d.mat.rows != header.height || d.mat.type() != CV_8UC1)
      std::abort();
  } catch (const core::Error&) {
  }
  return 0;
}

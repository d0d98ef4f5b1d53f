// libFuzzer target: the DXF reader (parse_dxf: dxflib's group parser, then blocks, transforms,
// units, flattening and layer checks) and the outline chaining on arbitrary text. Refusals are
// floorcast::core::Error; what is accepted holds finite points within the coordinate bound.
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <string_view>

#include "floorcast/core/error.hpp"
#include "floorcast/core/limits.hpp"
#include "floorcast/maptools/dxf.hpp"
#include "fuzz_files.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace floorcast;
  if (size == 0) return 0;
  // The first byte: units given or from $INSUNITS.
  maptools::DxfReadOptions o;
  if (data[0] & 1) o.unit_m = 0.001;
  const std::string_view text = fuzz::as_text(data + 1, size - 1);
  maptools::DxfDrawing d;
  try {
    d = maptools::parse_dxf(text, "fuzz.dxf", o);
  } catch (const core::Error&) {
    return 0;
  }
  std::vector<std::string> layers;
  for (const auto& [name, l] : d.layers) layers.push_back(name);
  for (const auto& p : d.paths)
    for (const auto& v : p.points)
      if (!core::limits::kCoordinate.contains(v.x) || !core::limits::kCoordinate.contains(v.y))
        std::abort();
  try {
    for (const auto& pl : maptools::dxf_outlines(d, layers))
      if (pl.points.size() != pl.bulges.size()) std::abort();
  } catch (const core::Error&) {
  }
  return 0;
}

#pragma once
// What the filter reads of a ray table: a non-owning view of the stored ranges (one contiguous
// run of angle_count values per cell, theta innermost) and the cast mask. The mmapped RayTable
// of pipeline/artifacts and the in-memory tables of the tests both provide one, so the filter
// itself depends on neither HDF5 nor a file.
#include <cstddef>
#include <cstdint>

#include "floorcast/core/angle_bins.hpp"
#include "floorcast/core/error.hpp"
#include "floorcast/core/geometry.hpp"

namespace floorcast::mcl {

struct RangeTableView {
  GridGeometry geometry{1, 1, 1.0};
  AngleBins angles{360};
  double range_scale_m = 0.001;  // metres per stored unit
  double max_range_m = 12.0;     // ranges are capped here
  const std::uint16_t* u16 = nullptr;  // exactly one of u16 / u8 is set
  const std::uint8_t* u8 = nullptr;
  const std::uint8_t* cast_mask = nullptr;  // one byte per cell, 1 = free (cast)

  void validate() const {
    if ((u16 == nullptr) == (u8 == nullptr)) fail("ray table view: exactly one of u16/u8 must be set");
    if (cast_mask == nullptr) fail("ray table view: no cast mask");
    if (!(range_scale_m > 0) || !(max_range_m > 0)) fail("ray table view: bad range scale or max range");
  }
  std::uint32_t raw(std::size_t cell, int k) const {
    const std::size_t i = cell * std::size_t(angles.count()) + std::size_t(k);
    return u16 ? u16[i] : u8[i];
  }
  double range_m(std::size_t cell, int k) const { return raw(cell, k) * range_scale_m; }
  bool free(std::size_t cell) const { return cast_mask[cell] != 0; }
};

}  // namespace floorcast::mcl

// libFuzzer target: the rays.h5 reader (RayTable::open: attributes, geometry, angle bins,
// encoding and scale, cast mask, the dataset's file offset and extent, then the read-only map)
// and describe_artifact on arbitrary bytes as the file. Every stored value of an accepted table
// is read through its view, so an offset or extent that points outside the file (a SIGBUS or
// an out-of-bounds read) is found here. Refusals are floorcast::core::Error; no HDF5 handle
// may leak.
#include <cstddef>
#include <cstdint>
#include <cstdlib>

#include "floorcast/artifacts/info.hpp"
#include "floorcast/artifacts/ray_table.hpp"
#include "floorcast/core/error.hpp"
#include "fuzz_files.hpp"
#include "h5_leaks.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace floorcast;
  const auto path = fuzz::write_scratch("rays.h5", fuzz::as_text(data, size));
  try {
    const artifacts::RayTable t = artifacts::RayTable::open(path);
    const artifacts::RayTableMeta& m = t.meta();
    const artifacts::RayTableView& v = t.view();
    const std::size_t cells = m.geometry.cell_count();
    if (t.cast_mask().size() != cells || v.geometry().cell_count() != cells) std::abort();
    std::uint64_t sum = 0;
    for (std::size_t c = 0; c < cells; ++c) {
      sum += v.was_cast(c);
      for (int k = 0; k < m.angles.count(); ++k) sum += v.raw(c, k);
    }
    // A lookup anywhere on the grid (and off it) stays within the table and the max range.
    const core::Vec2 o = m.geometry.origin_m();
    for (const double f : {-0.5, 0.0, 0.5, 0.999, 1.5}) {
      const double r =
          v.range_m({o.x + f * m.geometry.width_m(), o.y + f * m.geometry.height_m()}, f * 7.0);
      if (!(r >= 0 && r <= m.max_range_m)) std::abort();
    }
    if (sum == ~std::uint64_t{0}) std::abort();  // keeps the loads
  } catch (const core::Error&) {
  }
  fuzz::require_no_open_hdf5_objects("RayTable::open");
  try {
    artifacts::describe_artifact(path);
  } catch (const core::Error&) {
  }
  fuzz::require_no_open_hdf5_objects("describe_artifact");
  return 0;
}

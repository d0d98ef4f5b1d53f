// libFuzzer target: the grid.h5 reader (read_grid_file: format, version, attributes, shape,
// dtype, cell values, recorded hash) and describe_artifact on arbitrary bytes as the file.
// Seeds are real files of the project's writer (make_artifact_seeds.cpp). Refusals are
// floorcast::core::Error; an accepted grid matches its recorded hash; no HDF5 handle leaks.
#include <cstddef>
#include <cstdint>
#include <cstdlib>

#include "floorcast/artifacts/info.hpp"
#include "floorcast/artifacts/occupancy_grid.hpp"
#include "floorcast/core/error.hpp"
#include "fuzz_files.hpp"
#include "h5_leaks.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace floorcast;
  const auto path = fuzz::write_scratch("grid.h5", fuzz::as_text(data, size));
  try {
    const artifacts::GridFile g = artifacts::read_grid_file(path);
    if (g.grid.cells().size() != g.grid.geometry().cell_count()) std::abort();
    if (g.grid.content_sha256() != g.grid_sha256) std::abort();
    for (std::uint8_t c : g.grid.cells())
      if (c > 2) std::abort();
  } catch (const core::Error&) {
  }
  fuzz::require_no_open_hdf5_objects("read_grid_file");
  try {
    artifacts::describe_artifact(path);
  } catch (const core::Error&) {
  }
  fuzz::require_no_open_hdf5_objects("describe_artifact");
  return 0;
}

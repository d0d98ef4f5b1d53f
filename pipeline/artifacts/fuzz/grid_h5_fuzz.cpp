// libFuzzer target: the grid.h5 reader (read_grid_file: format, version, attributes, shape, dtype,
// cell values, recorded hash) and describe_artifact, on arbitrary bytes as the file (raw mutation:
// it reaches HDF5's own parsing as much as ours; artifact_fields_fuzz mutates only the values).
// Seeds are files of the project's writer (make_artifact_seeds.cpp). What is required:
// artifact_checks.hpp.
#include <cstddef>
#include <cstdint>

#include "artifact_checks.hpp"
#include "fuzz_files.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  floorcast::fuzz::check_grid_file(
      floorcast::fuzz::write_scratch("grid.h5", floorcast::fuzz::as_text(data, size)));
  return 0;
}

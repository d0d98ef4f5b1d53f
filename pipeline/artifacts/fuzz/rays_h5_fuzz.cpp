// libFuzzer target: the rays.h5 reader (RayTable::open: attributes, geometry, angle bins, encoding
// and scale, cast mask, the dataset's file offset and extent, then the read-only map) and
// describe_artifact, on arbitrary bytes as the file (raw mutation: it reaches HDF5's own parsing as
// much as ours; artifact_fields_fuzz mutates only the values). Seeds are files of the project's
// writer (make_artifact_seeds.cpp). What is required: artifact_checks.hpp.
#include <cstddef>
#include <cstdint>

#include "artifact_checks.hpp"
#include "fuzz_files.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  floorcast::fuzz::check_ray_table(
      floorcast::fuzz::write_scratch("rays.h5", floorcast::fuzz::as_text(data, size)));
  return 0;
}

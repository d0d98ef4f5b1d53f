// libFuzzer target: the navmesh.h5 reader (read_navmesh_file: ring tables and their offsets,
// mesh indices and adjacency, portal tables) and describe_artifact on arbitrary bytes as the
// file. What it accepts must validate again and have rings of at least 3 finite points.
// Refusals are floorcast::core::Error; no HDF5 handle may leak.
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdlib>

#include "floorcast/artifacts/info.hpp"
#include "floorcast/artifacts/navmesh.hpp"
#include "floorcast/core/error.hpp"
#include "fuzz_files.hpp"
#include "h5_leaks.hpp"

namespace {

void check_ring(const floorcast::artifacts::Ring& r) {
  if (r.size() < 3) std::abort();
  for (const auto& p : r)
    if (!std::isfinite(p.x) || !std::isfinite(p.y)) std::abort();
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace floorcast;
  const auto path = fuzz::write_scratch("navmesh.h5", fuzz::as_text(data, size));
  try {
    const artifacts::NavMeshFile f = artifacts::read_navmesh_file(path);
    f.mesh.validate();
    for (const auto* set : {&f.mesh.free_space, &f.mesh.eroded})
      for (const auto& poly : *set) {
        check_ring(poly.outer);
        for (const auto& h : poly.holes) check_ring(h);
      }
  } catch (const core::Error&) {
  }
  fuzz::require_no_open_hdf5_objects("read_navmesh_file");
  try {
    artifacts::describe_artifact(path);
  } catch (const core::Error&) {
  }
  fuzz::require_no_open_hdf5_objects("describe_artifact");
  return 0;
}

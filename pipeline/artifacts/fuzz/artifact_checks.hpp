#pragma once
// What the artifact fuzz targets require of the three readers, on whatever file they are given:
// refuse with floorcast::core::Error or return something that holds its invariants, and in
// either case leave no HDF5 object open (a leaked handle keeps the file open, and HDF5 then
// hands the stale file to the next open of the same path). Shared by the raw-bytes targets
// ({grid,rays,navmesh}_h5_fuzz) and the field-patching one (artifact_fields_fuzz).
#include <hdf5.h>

#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <filesystem>

#include "floorcast/artifacts/info.hpp"
#include "floorcast/artifacts/navmesh.hpp"
#include "floorcast/artifacts/occupancy_grid.hpp"
#include "floorcast/artifacts/ray_table.hpp"
#include "floorcast/core/error.hpp"

namespace floorcast::fuzz {

inline void require_no_open_hdf5_objects(const char* after) {
  const ssize_t open = H5Fget_obj_count(H5F_OBJ_ALL, H5F_OBJ_ALL);
  if (open != 0) {
    std::fprintf(stderr, "%zd HDF5 objects still open after %s\n", open, after);
    std::abort();
  }
}

inline void describe(const std::filesystem::path& path) {
  try {
    artifacts::describe_artifact(path);
  } catch (const core::Error&) {
  }
  require_no_open_hdf5_objects("describe_artifact");
}

// An accepted grid matches its recorded hash and holds only cell codes.
inline void check_grid_file(const std::filesystem::path& path) {
  try {
    const artifacts::GridFile g = artifacts::read_grid_file(path);
    if (g.grid.cells().size() != g.grid.geometry().cell_count()) std::abort();
    if (g.grid.content_sha256() != g.grid_sha256) std::abort();
    for (std::uint8_t c : g.grid.cells())
      if (c > 2) std::abort();
  } catch (const core::Error&) {
  }
  require_no_open_hdf5_objects("read_grid_file");
  describe(path);
}

// Every stored value of an accepted table is read through its view, so an offset or extent
// that points outside the file (a SIGBUS or an out-of-bounds read) shows here; lookups on and
// off the grid stay within [0, max range].
inline void check_ray_table(const std::filesystem::path& path) {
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
    const core::Vec2 o = m.geometry.origin_m();
    for (const double f : {-0.5, 0.0, 0.5, 0.999, 1.5}) {
      const double r =
          v.range_m({o.x + f * m.geometry.width_m(), o.y + f * m.geometry.height_m()}, f * 7.0);
      if (!(r >= 0 && r <= m.max_range_m)) std::abort();
    }
    if (sum == ~std::uint64_t{0}) std::abort();  // keeps the loads
  } catch (const core::Error&) {
  }
  require_no_open_hdf5_objects("RayTable::open");
  describe(path);
}

inline void check_ring(const artifacts::Ring& r) {
  if (r.size() < 3) std::abort();
  for (const auto& p : r)
    if (!std::isfinite(p.x) || !std::isfinite(p.y)) std::abort();
}

// An accepted mesh validates again and has rings of at least 3 finite points.
inline void check_navmesh_file(const std::filesystem::path& path) {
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
  require_no_open_hdf5_objects("read_navmesh_file");
  describe(path);
}

}  // namespace floorcast::fuzz

#pragma once
// Test helper: writes an in-memory table to rays.h5 with the artifacts' writer.
#include <filesystem>
#include <string>

#include "floorcast/artifacts/ray_table.hpp"
#include "floorcast/mcl_testing/test_table.hpp"

namespace floorcast::replay::testing {

inline void write_table_file(const std::filesystem::path& path,
                             const mcl::testing::InMemoryTable& t,
                             const std::string& grid_sha256 = std::string(64, '0')) {
  artifacts::RayTableMeta m;
  m.geometry = t.view.geometry();
  m.angles = t.view.angles();
  m.max_range_m = t.view.max_range_m();
  m.encoding = t.view.is_u16() ? artifacts::RangeEncoding::U16 : artifacts::RangeEncoding::U8;
  m.range_scale_m = t.view.range_scale_m();
  m.grid_sha256 = grid_sha256;
  m.generator = "replay_test";
  artifacts::RayTableWriter w(path, m, t.mask);
  w.write_rows(0, m.geometry.rows(),
               t.view.is_u16() ? static_cast<const void*>(t.ranges.data())
                               : static_cast<const void*>(t.u8_ranges.data()));
  w.commit();
}

}  // namespace floorcast::replay::testing

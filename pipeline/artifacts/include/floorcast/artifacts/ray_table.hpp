#pragma once
// The ray table artifact (rays.h5): for every cell of a grid and every angle bin, the range
// from the cell's centre to the nearest obstacle. One contiguous dataset /ranges of shape
// [rows][cols][angle_count] (theta innermost, so one cell's ranges are one contiguous run),
// page-aligned in the file so the runtime maps it read-only with no HDF5 call per lookup.
// Format: docs/formats.md#raysh5.
#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "floorcast/artifacts/ray_table_view.hpp"
#include "floorcast/core/angle_bins.hpp"
#include "floorcast/core/geometry.hpp"

namespace floorcast::artifacts {

// uint16: range = value * range_scale_m (default 1 mm, so up to 65.535 m).
// uint8:  range = value * range_scale_m with range_scale_m = the cell size (255 cells: 12.75 m
//         at 5 cm), half the memory.
enum class RangeEncoding { U16, U8 };

const char* to_string(RangeEncoding e);
RangeEncoding range_encoding_from_string(const std::string& s);  // "uint16" | "uint8"

struct RayTableMeta {
  core::GridGeometry geometry{1, 1, 1.0};
  core::AngleBins angles{360};
  double max_range_m = 12.0;
  RangeEncoding encoding = RangeEncoding::U16;
  double range_scale_m = 0.001;          // metres per stored unit
  std::string grid_sha256;               // content_sha256() of the grid it was cast from
  std::string geometry_source = "grid";  // "grid" (cell boundaries) or "polygons"
  std::string border = "wall";           // "wall" or "max-range"
  std::string generator;                 // e.g. "raycast-gen 0.1.0"
  int module = -1;

  std::size_t bytes_per_range() const { return encoding == RangeEncoding::U16 ? 2 : 1; }
  std::size_t entry_count() const { return geometry.cell_count() * std::size_t(angles.count()); }
  std::size_t table_bytes() const { return entry_count() * bytes_per_range(); }
  // Throws unless every field is in range: max range > 0 and finite, the scale represents the
  // max range, the strings are known values.
  void validate() const;
};

inline constexpr const char* kRaysFormat = "floorcast.rays";
inline constexpr int kRaysFormatVersion = 1;
inline constexpr std::size_t kRaysAlignment = 4096;

// Streams a table into a new file: rows are written in order, in slabs, then commit() renames
// the temporary file over the target. Destroying it without commit() removes the temporary.
class RayTableWriter {
 public:
  // cast_mask: one byte per cell (row-major, row 0 at the bottom), 1 = cast, 0 = not cast
  // (obstacle or unknown; its ranges are 0).
  RayTableWriter(std::filesystem::path target, RayTableMeta meta,
                 const std::vector<std::uint8_t>& cast_mask);
  ~RayTableWriter();
  RayTableWriter(const RayTableWriter&) = delete;
  RayTableWriter& operator=(const RayTableWriter&) = delete;

  const RayTableMeta& meta() const { return meta_; }
  // Writes rows [row0, row0 + row_count): row_count * cols * angle_count values of the
  // encoding's type (uint16_t or uint8_t), row-major, theta innermost. Rows must come in order.
  void write_rows(int row0, int row_count, const void* values);
  void commit();

 private:
  struct Impl;
  RayTableMeta meta_;
  std::unique_ptr<Impl> impl_;
};

// What a consumer expects of a table; anything set is checked on open.
struct RayTableExpectation {
  std::optional<std::string> grid_sha256;
  std::optional<core::GridGeometry> geometry;
  std::optional<int> angle_count;
};

// A read-only memory map of a table. Opening reads the metadata with HDF5, finds the dataset's
// byte offset (H5Dget_offset), closes HDF5 and maps the bytes; view() reads them with plain
// loads.
class RayTable {
 public:
  static RayTable open(const std::filesystem::path& path, const RayTableExpectation& expect = {});
  RayTable(RayTable&&) noexcept;
  RayTable& operator=(RayTable&&) noexcept;
  ~RayTable();

  const RayTableMeta& meta() const { return meta_; }
  const std::filesystem::path& path() const { return path_; }

  // The lookups (RayTableView): valid while this table lives (moves keep it valid).
  const RayTableView& view() const { return *view_; }
  const std::vector<std::uint8_t>& cast_mask() const { return cast_mask_; }

 private:
  RayTable() = default;
  void unmap();
  std::filesystem::path path_;
  RayTableMeta meta_;
  std::vector<std::uint8_t> cast_mask_;
  void* map_ = nullptr;
  std::size_t map_len_ = 0;
  std::optional<RayTableView> view_;  // over map_ and cast_mask_
};

}  // namespace floorcast::artifacts

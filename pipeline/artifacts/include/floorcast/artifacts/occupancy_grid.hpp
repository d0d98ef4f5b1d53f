#pragma once
// The occupancy grid artifact (grid.h5): the stage-1 output of `map-tools grid`, the input of
// raycast-gen. Format: docs/formats.md#gridh5.
#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include "floorcast/core/geometry.hpp"

namespace floorcast::artifacts {

// Cell states as stored in grid.h5's /occupancy dataset (uint8). Any other value is refused.
enum class Cell : std::uint8_t { Free = 0, Occupied = 1, Unknown = 2 };

class OccupancyGrid {
 public:
  // All cells `fill`.
  explicit OccupancyGrid(core::GridGeometry geometry, Cell fill = Cell::Unknown);
  // Takes row-major cells, row 0 at the bottom; throws unless cells.size() == cell_count() and
  // every value is a Cell.
  OccupancyGrid(core::GridGeometry geometry, std::vector<std::uint8_t> cells);

  const core::GridGeometry& geometry() const { return geometry_; }
  Cell at(core::CellIndex c) const { return Cell(cells_[geometry_.linear(c)]); }
  void set(core::CellIndex c, Cell v) { cells_[geometry_.linear(c)] = std::uint8_t(v); }
  // Outside the grid counts as occupied (the border is a wall).
  bool occupied_or_outside(core::CellIndex c) const {
    return !geometry_.contains(c) || at(c) == Cell::Occupied;
  }
  const std::vector<std::uint8_t>& cells() const { return cells_; }
  std::size_t count(Cell v) const;

  // SHA-256 over the geometry (rows, cols, resolution, origin) and the cells: what a ray table
  // records as grid_sha256 and checks against.
  std::string content_sha256() const;

  friend bool operator==(const OccupancyGrid&, const OccupancyGrid&) = default;

 private:
  core::GridGeometry geometry_;
  std::vector<std::uint8_t> cells_;
};

// Where a grid came from, recorded as attributes.
struct GridProvenance {
  std::string source;         // what it was made from, e.g. "data/modules/03/plan.png"
  std::string source_sha256;  // hash of the source file(s) ("" if unknown)
  std::string generator;      // tool and version, e.g. "map-tools grid 0.1.0"
  int module = -1;            // building module id, -1 if none
};

struct GridFile {
  OccupancyGrid grid;
  GridProvenance provenance;
  std::string grid_sha256;  // as recorded; read_grid_file verifies it equals grid.content_sha256()
};

inline constexpr const char* kGridFormat = "floorcast.grid";
inline constexpr int kGridFormatVersion = 1;

// Writes atomically (temporary file + rename).
void write_grid_file(const std::filesystem::path& path, const OccupancyGrid& grid,
                     const GridProvenance& provenance);
// Validates format name and version, shape, dtype, cell values and the recorded hash.
GridFile read_grid_file(const std::filesystem::path& path);

}  // namespace floorcast::artifacts

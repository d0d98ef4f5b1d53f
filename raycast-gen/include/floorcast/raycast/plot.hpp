#pragma once
// `raycast-gen plot`: one cell's rays drawn to their hits over the map (Figure 25 of the
// reference appendices): the source grid (free white, occupied black, unknown grey), polygon
// edges in blue when the table was cast from polygons, rays in red, hits as green crosses.
#include <filesystem>
#include <vector>

#include "floorcast/artifacts/navmesh.hpp"
#include "floorcast/artifacts/occupancy_grid.hpp"
#include "floorcast/artifacts/ray_table.hpp"

namespace floorcast::raycast {

struct PlotOptions {
  core::CellIndex cell;    // table cell (row, col)
  int max_side_px = 1000;  // the picture's longer side
};

// Writes a PNG atomically. Throws unless the cell is inside the table and `grid` is the
// table's source (core::StaleArtifactError).
void plot_cell(const artifacts::RayTable& table, const artifacts::OccupancyGrid& grid,
               const std::vector<artifacts::PolygonWithHoles>& polygons, const PlotOptions& options,
               const std::filesystem::path& out_png);

}  // namespace floorcast::raycast

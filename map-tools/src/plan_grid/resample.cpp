// Step 9: pixels -> grid cells; also resample_grid for imported maps.
#include <algorithm>
#include <cmath>

#include "floorcast/core/error.hpp"
#include "floorcast/core/limits.hpp"
#include "steps.hpp"

namespace floorcast::maptools {

namespace plan_grid {

std::vector<std::pair<int, int>> cell_ranges(int cells, double units_per_cell) {
  std::vector<std::pair<int, int>> out{std::size_t(cells)};
  constexpr double kEps = 1e-9;
  for (int i = 0; i < cells; ++i)
    out[std::size_t(i)] = {int(std::floor(i * units_per_cell + kEps)),
                           int(std::ceil((i + 1) * units_per_cell - kEps))};
  return out;
}

artifacts::OccupancyGrid resample_free(const cv::Mat& free, const Frame& fr, double resolution_m) {
  const double ppc = resolution_m / fr.p;
  const int cols = int(std::ceil(fr.w / ppc - 1e-9)), rows = int(std::ceil(fr.h / ppc - 1e-9));
  const core::GridGeometry g(rows, cols, resolution_m, fr.origin);
  const auto cr = cell_ranges(cols, ppc), rr = cell_ranges(rows, ppc);
  std::vector<std::uint8_t> cells(g.cell_count(), std::uint8_t(artifacts::Cell::Occupied));
  std::vector<std::uint8_t> row_and(std::size_t(fr.w));
  for (int R = 0; R < rows; ++R) {
    const auto [k0, k1] = rr[std::size_t(R)];
    if (k1 > fr.h) continue;
    std::fill(row_and.begin(), row_and.end(), std::uint8_t(255));
    for (int k = k0; k < k1; ++k) {
      const std::uint8_t* px = free.ptr<std::uint8_t>(fr.h - 1 - k);  // k counts up from the bottom
      for (int c = 0; c < fr.w; ++c) row_and[std::size_t(c)] &= px[c];
    }
    std::uint8_t* out = cells.data() + std::size_t(R) * std::size_t(cols);
    for (int C = 0; C < cols; ++C) {
      const auto [c0, c1] = cr[std::size_t(C)];
      if (c1 > fr.w) continue;
      bool all = true;
      for (int c = c0; c < c1 && all; ++c) all = row_and[std::size_t(c)] != 0;
      if (all) out[C] = std::uint8_t(artifacts::Cell::Free);
    }
  }
  return artifacts::OccupancyGrid(g, std::move(cells));
}

}  // namespace plan_grid

artifacts::OccupancyGrid resample_grid(const artifacts::OccupancyGrid& grid, double resolution_m) {
  const core::GridGeometry& fg = grid.geometry();
  if (!std::isfinite(resolution_m) || resolution_m + 1e-12 < fg.resolution_m())
    core::fail("resolution ", resolution_m, " m is finer than the grid's ", fg.resolution_m(),
               " m");
  const double ppc = resolution_m / fg.resolution_m();
  core::limits::kCellSize.check(resolution_m, "grid resolution (--res)");
  const int cols = int(std::ceil(fg.cols() / ppc - 1e-9)),
            rows = int(std::ceil(fg.rows() / ppc - 1e-9));
  const core::GridGeometry g(rows, cols, resolution_m, fg.origin_m());
  const auto cr = plan_grid::cell_ranges(cols, ppc), rr = plan_grid::cell_ranges(rows, ppc);
  std::vector<std::uint8_t> cells(g.cell_count());
  for (int R = 0; R < rows; ++R)
    for (int C = 0; C < cols; ++C) {
      bool occupied = false, unknown = false;
      const auto [r0, r1] = rr[std::size_t(R)];
      const auto [c0, c1] = cr[std::size_t(C)];
      if (r1 > fg.rows() || c1 > fg.cols()) occupied = true;
      for (int r = r0; r < std::min(r1, fg.rows()) && !occupied; ++r)
        for (int c = c0; c < std::min(c1, fg.cols()); ++c) {
          const artifacts::Cell v = grid.at({r, c});
          occupied |= v == artifacts::Cell::Occupied;
          unknown |= v == artifacts::Cell::Unknown;
        }
      cells[g.linear({R, C})] = std::uint8_t(occupied  ? artifacts::Cell::Occupied
                                             : unknown ? artifacts::Cell::Unknown
                                                       : artifacts::Cell::Free);
    }
  return artifacts::OccupancyGrid(g, std::move(cells));
}

}  // namespace floorcast::maptools

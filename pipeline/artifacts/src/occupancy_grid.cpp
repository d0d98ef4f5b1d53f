#include "floorcast/artifacts/occupancy_grid.hpp"

#include <algorithm>
#include <cstring>

#include "common.hpp"
#include "floorcast/core/atomic_file.hpp"
#include "floorcast/core/sha256.hpp"

namespace floorcast::artifacts {

OccupancyGrid::OccupancyGrid(core::GridGeometry geometry, Cell fill)
    : geometry_(geometry), cells_(geometry.cell_count(), std::uint8_t(fill)) {}

OccupancyGrid::OccupancyGrid(core::GridGeometry geometry, std::vector<std::uint8_t> cells)
    : geometry_(geometry), cells_(std::move(cells)) {
  if (cells_.size() != geometry_.cell_count())
    core::fail("occupancy grid: ", cells_.size(), " cells given for a ", geometry_.rows(), " x ",
               geometry_.cols(), " grid");
  for (std::size_t i = 0; i < cells_.size(); ++i)
    if (cells_[i] > std::uint8_t(Cell::Unknown)) {
      const core::CellIndex c = geometry_.cell_at(i);
      core::fail("occupancy grid: cell (row ", c.row, ", col ", c.col, ") has value ",
                 int(cells_[i]), ", expected 0 (free), 1 (occupied) or 2 (unknown)");
    }
}

std::size_t OccupancyGrid::count(Cell v) const {
  return std::size_t(std::count(cells_.begin(), cells_.end(), std::uint8_t(v)));
}

std::string OccupancyGrid::content_sha256() const {
  core::Sha256 h;
  // Geometry as exact text (17 significant digits round-trip a double), then the cells.
  h.update(core::str_cat("floorcast.grid/1 ", geometry_.rows(), " ", geometry_.cols(), " "));
  char buf[96];
  std::snprintf(buf, sizeof buf, "%.17g %.17g %.17g\n", geometry_.resolution_m(),
                geometry_.origin_m().x, geometry_.origin_m().y);
  h.update(std::string_view(buf));
  h.update(cells_.data(), cells_.size());
  return h.hex_digest();
}

void write_grid_file(const std::filesystem::path& path, const OccupancyGrid& grid,
                     const GridProvenance& provenance) {
  core::write_atomically(path, [&](const std::filesystem::path& tmp) {
    auto f = h5::File::create(tmp, path.string());
    detail::write_header(f, kGridFormat, kGridFormatVersion, provenance.generator);
    detail::write_geometry(f, grid.geometry());
    f.set_string("source", provenance.source);
    f.set_string("source_sha256", provenance.source_sha256);
    f.set_int("module", provenance.module);
    f.set_string("grid_sha256", grid.content_sha256());
    f.set_string("cell_values", "0=free 1=occupied 2=unknown; row 0 = bottom (y = origin_m[1])");
    const auto& g = grid.geometry();
    f.write_dataset("/occupancy", H5T_NATIVE_UINT8, {hsize_t(g.rows()), hsize_t(g.cols())},
                    grid.cells().data());
    f.close();
  });
}

GridFile read_grid_file(const std::filesystem::path& path) {
  auto f = h5::File::open_read(path);
  detail::check_header(f, kGridFormat, kGridFormatVersion, "map-tools grid");
  const core::GridGeometry g = detail::read_geometry(f);
  const auto shape = f.dataset_shape("/occupancy", H5T_INTEGER, 1, 2);
  if (shape[0] != hsize_t(g.rows()) || shape[1] != hsize_t(g.cols()))
    core::fail(f.name(), ": /occupancy is ", shape[0], " x ", shape[1], ", but the attributes say ",
               g.rows(), " x ", g.cols());
  std::vector<std::uint8_t> cells(g.cell_count());
  f.read_dataset("/occupancy", H5T_NATIVE_UINT8, cells.data());
  GridProvenance prov;
  prov.generator = f.get_string("generator");
  prov.source = f.get_string("source");
  prov.source_sha256 = f.get_string("source_sha256");
  prov.module = int(f.get_int("module"));
  const std::string recorded = f.get_string("grid_sha256");
  OccupancyGrid grid = [&] {
    try {
      return OccupancyGrid(g, std::move(cells));
    } catch (const core::Error& e) {
      core::fail(f.name(), ": ", e.what());
    }
  }();
  if (grid.content_sha256() != recorded)
    core::fail(f.name(),
               ": contents do not match the recorded grid_sha256 (corrupt file): rebuild it");
  return GridFile{std::move(grid), std::move(prov), recorded};
}

}  // namespace floorcast::artifacts

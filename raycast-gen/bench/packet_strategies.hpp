#pragma once
// The ray groupings the raycast benchmark compares with the table builder's 4 x 4 tiles
// (docs/performance.md#raycast-gen), as raycast::PacketStrategy implementations: they are
// measurements, not product code, so they live here. Each one's table is the default's to a
// unit (every entry is settled exactly; raycast_strategies_test).
#include <algorithm>
#include <cstdint>
#include <limits>
#include <optional>
#include <span>
#include <vector>

#include "floorcast/casters/casters.hpp"
#include "floorcast/raycast/cast_table.hpp"
#include "floorcast/raycast/embree_scene.hpp"

namespace floorcast::raycast_bench {

namespace rc = floorcast::raycast;

// Step 0 and 1 of the optimisation steps: 16 consecutive angles from one cell
// (rtcIntersect16 with a common origin); step 0 also casts the blocked cells.
class AnglesSameCell final : public rc::PacketStrategy {
 public:
  explicit AnglesSameCell(bool cast_blocked_cells = false) : all_(cast_blocked_cells) {}
  int cells_per_call() const override { return 1; }
  bool cast_blocked_cells() const override { return all_; }
  void cast(const rc::EmbreeScene& scene, std::span<const core::CellIndex>,
            std::span<const core::Vec2> origins, std::span<const core::Vec2> dirs,
            double max_range_m, double* out) const override {
    const int A = int(dirs.size());
    for (std::size_t i = 0; i < origins.size(); ++i)
      for (int k0 = 0; k0 < A; k0 += 16)
        scene.cast_same_origin16(origins[i], &dirs[std::size_t(k0)], std::min(16, A - k0),
                                 max_range_m, out + i * dirs.size() + std::size_t(k0));
  }

 private:
  bool all_;
};

// rtcIntersect1M over up to kStreamMax cells of the band for one angle at a time.
class Stream final : public rc::PacketStrategy {
 public:
  int cells_per_call() const override { return rc::EmbreeScene::kStreamMax; }
  void cast(const rc::EmbreeScene& scene, std::span<const core::CellIndex>,
            std::span<const core::Vec2> origins, std::span<const core::Vec2> dirs,
            double max_range_m, double* out) const override {
    constexpr int S = rc::EmbreeScene::kStreamMax;
    core::Vec2 ds[S];
    double r[S];
    const int m = int(origins.size());
    for (std::size_t k = 0; k < dirs.size(); ++k) {
      std::fill(ds, ds + m, dirs[k]);
      scene.cast_stream(origins.data(), ds, m, max_range_m, r);
      for (int i = 0; i < m; ++i) out[std::size_t(i) * dirs.size() + k] = r[i];
    }
  }
};

// rtcIntersect1 per ray.
class Single final : public rc::PacketStrategy {
 public:
  int cells_per_call() const override { return 1; }
  void cast(const rc::EmbreeScene& scene, std::span<const core::CellIndex>,
            std::span<const core::Vec2> origins, std::span<const core::Vec2> dirs,
            double max_range_m, double* out) const override {
    for (std::size_t i = 0; i < origins.size(); ++i)
      for (std::size_t k = 0; k < dirs.size(); ++k)
        out[i * dirs.size() + k] = scene.cast1(origins[i], dirs[k], max_range_m);
  }
};

// Chessboard distance transform (two passes, Rosenfeld & Pfaltz 1966) of the blocking cells:
// D = 1 for a cell next to a blocking one. The nearest blocking square is then at least
// (D - 1/2) cells from the centre in the L-infinity norm, hence in the Euclidean one.
inline std::vector<float> clearances(const artifacts::OccupancyGrid& g, casters::Border border,
                                     const casters::TableLattice& lat, double eps) {
  const core::GridGeometry& geo = g.geometry();
  const int R = geo.rows(), C = geo.cols();
  const int big = std::numeric_limits<int>::max() / 4;
  std::vector<int> d(geo.cell_count());
  for (int r = 0; r < R; ++r)
    for (int c = 0; c < C; ++c) {
      int v = casters::blocks(g.at({r, c})) ? 0 : big;
      if (border == casters::Border::Wall) v = std::min({v, r + 1, c + 1, R - r, C - c});
      d[geo.linear({r, c})] = v;
    }
  auto at = [&](int r, int c) -> int& {
    return d[std::size_t(r) * std::size_t(C) + std::size_t(c)];
  };
  for (int r = 0; r < R; ++r)
    for (int c = 0; c < C; ++c) {
      int& v = at(r, c);
      if (c > 0) v = std::min(v, at(r, c - 1) + 1);
      if (r > 0) {
        v = std::min(v, at(r - 1, c) + 1);
        if (c > 0) v = std::min(v, at(r - 1, c - 1) + 1);
        if (c + 1 < C) v = std::min(v, at(r - 1, c + 1) + 1);
      }
    }
  for (int r = R - 1; r >= 0; --r)
    for (int c = C - 1; c >= 0; --c) {
      int& v = at(r, c);
      if (c + 1 < C) v = std::min(v, at(r, c + 1) + 1);
      if (r + 1 < R) {
        v = std::min(v, at(r + 1, c) + 1);
        if (c + 1 < C) v = std::min(v, at(r + 1, c + 1) + 1);
        if (c > 0) v = std::min(v, at(r + 1, c - 1) + 1);
      }
    }
  const core::GridGeometry& tg = lat.geometry;
  std::vector<float> out(tg.cell_count(), 0.0f);
  for (int r = 0; r < tg.rows(); ++r)
    for (int c = 0; c < tg.cols(); ++c) {
      const core::CellIndex s = lat.source_cell({r, c});
      if (!geo.contains(s)) continue;
      const int v = at(s.row, s.col);
      if (v <= 0 || v >= big) continue;
      // Margin: the extension eps plus float rounding of Embree's t.
      const double lower = (v - 0.5) * geo.resolution_m() - 2 * eps - 1e-6;
      out[tg.linear({r, c})] = lower > 0 ? float(lower * (1.0 - 1e-5)) : 0.0f;
    }
  return out;
}

// Step 5: the tiles of 16 same-angle cells, each ray started at its cell's clearance (tnear)
// instead of 0 (measured: no gain, performance.md). Grid geometry only.
class ClearanceTiles final : public rc::PacketStrategy {
 public:
  void prepare(const artifacts::OccupancyGrid& grid, const rc::CastOptions& options,
               const casters::TableLattice& lattice, const rc::EmbreeScene& scene) override {
    lattice_ = lattice.geometry;
    clearance_ = options.geometry == rc::GeometrySource::Grid
                     ? clearances(grid, options.border, lattice, scene.extension_m())
                     : std::vector<float>(lattice.geometry.cell_count(), 0.0f);
  }
  void cast(const rc::EmbreeScene& scene, std::span<const core::CellIndex> cells,
            std::span<const core::Vec2> origins, std::span<const core::Vec2> dirs,
            double max_range_m, double* out) const override {
    const int m = int(origins.size());
    float tnear[16] = {};
    double r[16];
    for (int i = 0; i < m; ++i) tnear[i] = clearance_[lattice_->linear(cells[std::size_t(i)])];
    for (std::size_t k = 0; k < dirs.size(); ++k) {
      scene.cast_same_direction16(origins.data(), m, dirs[k], max_range_m, r, tnear);
      for (int i = 0; i < m; ++i) out[std::size_t(i) * dirs.size() + k] = r[i];
    }
  }

 private:
  std::optional<core::GridGeometry> lattice_;
  // Per table cell: a distance every ray from its centre travels before it can touch a
  // blocking square (0 when unknown), minus a safety margin for Embree's float error.
  std::vector<float> clearance_;
};

}  // namespace floorcast::raycast_bench

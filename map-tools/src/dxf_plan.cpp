// From a DXF drawing's curves to the two maps: closed outlines (chained from pieces where
// needed), the free space as exact polygons (the navmesh builder's, so grid and navmesh share
// it), and the grid rasterised from those polygons at the cell size.
#include <algorithm>
#include <cmath>
#include <limits>
#include <set>
#include <unordered_map>

#include "floorcast/core/error.hpp"
#include "floorcast/core/limits.hpp"
#include "floorcast/maptools/dxf_maps.hpp"

namespace floorcast::maptools {
namespace {

using core::Vec2;

std::string at(Vec2 p) {
  return core::str_cat("(", std::round(p.x * 1000) / 1000, ", ", std::round(p.y * 1000) / 1000,
                       ")");
}

// Ends of the open paths on a lattice of join_m, for finding the piece that continues a chain.
class EndIndex {
 public:
  EndIndex(double cell) : cell_(cell) {}
  void add(Vec2 p, std::size_t id) { map_[key(p)].push_back(id); }
  // Unused ids with an end within join of p (searching the 3 x 3 neighbouring lattice cells).
  template <class F>
  std::optional<std::size_t> find(Vec2 p, const F& usable) const {
    const auto [kx, ky] = split(p);
    for (long dx = -1; dx <= 1; ++dx)
      for (long dy = -1; dy <= 1; ++dy) {
        const auto it = map_.find(pack(kx + dx, ky + dy));
        if (it == map_.end()) continue;
        for (std::size_t id : it->second)
          if (usable(id)) return id;
      }
    return std::nullopt;
  }

 private:
  std::pair<long, long> split(Vec2 p) const {
    return {long(std::floor(p.x / cell_)), long(std::floor(p.y / cell_))};
  }
  static std::uint64_t pack(long x, long y) {
    return (std::uint64_t(std::uint32_t(x)) << 32) | std::uint32_t(y);
  }
  std::uint64_t key(Vec2 p) const {
    const auto [x, y] = split(p);
    return pack(x, y);
  }
  double cell_;
  std::unordered_map<std::uint64_t, std::vector<std::size_t>> map_;
};

Polyline to_polyline(const DxfPath& p, std::vector<Vec2> pts) {
  Polyline pl;
  pl.id = core::str_cat(p.entity, " at line ", p.line, " on layer ", p.layer);
  pl.points = std::move(pts);
  pl.bulges.assign(pl.points.size(), 0.0);
  pl.lines.assign(pl.points.size(), p.line);
  return pl;
}

}  // namespace

std::vector<Polyline> dxf_outlines(const DxfDrawing& d, const std::vector<std::string>& layers,
                                   double join_m) {
  const std::set<std::string> want(layers.begin(), layers.end());
  std::vector<Polyline> out;
  std::vector<std::size_t> open;
  for (std::size_t i = 0; i < d.paths.size(); ++i) {
    const DxfPath& p = d.paths[i];
    if (!want.count(p.layer) || p.points.size() < 2) continue;
    if (p.closed)
      out.push_back(to_polyline(p, p.points));
    else if (norm(p.points.front() - p.points.back()) <= join_m && p.points.size() > 3)
      out.push_back(to_polyline(p, {p.points.begin(), p.points.end() - 1}));  // closes itself
    else
      open.push_back(i);
  }
  // Chains: from an unused piece, follow the piece whose end meets the chain's end until the
  // chain returns to its start. CAD draws walls as LINE and ARC pieces meeting end to end; where
  // three pieces meet (a T junction), the first found continues the chain.
  EndIndex ends(join_m);
  for (std::size_t k = 0; k < open.size(); ++k) {
    ends.add(d.paths[open[k]].points.front(), k);
    ends.add(d.paths[open[k]].points.back(), k);
  }
  std::vector<bool> used(open.size(), false);
  for (std::size_t k = 0; k < open.size(); ++k) {
    if (used[k]) continue;
    used[k] = true;
    const DxfPath& first = d.paths[open[k]];
    std::vector<Vec2> chain = first.points;
    std::size_t pieces = 1;
    while (norm(chain.back() - chain.front()) > join_m || pieces < 2) {
      const Vec2 end = chain.back();
      const auto next = ends.find(end, [&](std::size_t id) {
        if (used[id]) return false;
        const DxfPath& q = d.paths[open[id]];
        return norm(q.points.front() - end) <= join_m || norm(q.points.back() - end) <= join_m;
      });
      if (!next) {
        if (pieces >= 2 && norm(chain.back() - chain.front()) <= join_m) break;
        core::fail(d.source, ": ", first.entity, " at line ", first.line, " on layer ", first.layer,
                   " starts a chain of ", pieces, " piece", pieces == 1 ? "" : "s",
                   " that stays open from ", at(chain.front()), " to ", at(end),
                   " m: walls must be closed outlines, or pieces meeting end to end within ",
                   join_m * 1000,
                   " mm; close it in the drawing, or leave its layer out of --layers (door "
                   "leaves and swing arcs belong on their own layer)");
      }
      used[*next] = true;
      ++pieces;
      const DxfPath& q = d.paths[open[*next]];
      if (norm(q.points.front() - end) <= join_m)
        chain.insert(chain.end(), q.points.begin() + 1, q.points.end());
      else
        chain.insert(chain.end(), q.points.rbegin() + 1, q.points.rend());
    }
    chain.pop_back();  // back to the start
    out.push_back(to_polyline(first, std::move(chain)));
    out.back().id += core::str_cat(" (", pieces, " pieces)");
  }
  return out;
}

artifacts::OccupancyGrid rasterize_free_space(const std::vector<artifacts::PolygonWithHoles>& free,
                                              const core::GridGeometry& g) {
  const double res = g.resolution_m();
  const Vec2 o = g.origin_m();
  const int rows = g.rows(), cols = g.cols();
  std::vector<std::uint8_t> inside(g.cell_count(), 0), touched(g.cell_count(), 0);
  std::vector<std::pair<Vec2, Vec2>> edges;  // in cell units
  const auto cellu = [&](Vec2 p) {
    // Snap to the lattice within 1e-9 cell: a wall on a cell boundary touches neither side.
    const auto s = [](double v) {
      const double r = std::round(v);
      return std::abs(v - r) < 1e-9 ? r : v;
    };
    return Vec2{s((p.x - o.x) / res), s((p.y - o.y) / res)};
  };
  for (const auto& p : free) {
    for (const artifacts::Ring* r : [&] {
           std::vector<const artifacts::Ring*> v{&p.outer};
           for (const auto& h : p.holes) v.push_back(&h);
           return v;
         }())
      for (std::size_t i = 0; i < r->size(); ++i)
        edges.emplace_back(cellu((*r)[i]), cellu((*r)[(i + 1) % r->size()]));
  }
  // 1. Centres inside (even-odd), by a scanline through each row of centres.
  std::vector<double> xs;
  for (int r = 0; r < rows; ++r) {
    const double y = r + 0.5;
    xs.clear();
    for (const auto& [a, b] : edges)
      if ((a.y > y) != (b.y > y)) xs.push_back(a.x + (y - a.y) * (b.x - a.x) / (b.y - a.y));
    std::sort(xs.begin(), xs.end());
    for (std::size_t k = 0; k + 1 < xs.size(); k += 2) {
      const int from = std::max(0, int(std::ceil(xs[k] - 0.5)));
      const int to = std::min(cols - 1, int(std::floor(xs[k + 1] - 0.5)));
      for (int c = from; c <= to; ++c)
        inside[std::size_t(r) * std::size_t(cols) + std::size_t(c)] = 1;
    }
  }
  // 2. Cells whose open interior an edge passes through: part of them is not free. Per column
  // strip the edge crosses, the rows its clipped piece spans.
  const auto open_range = [](double lo, double hi, int n) {
    // Integers i with (i, i + 1) meeting [lo, hi] (a point lo == hi on a lattice line meets none).
    int i0, i1;
    if (lo == hi) {
      if (lo == std::floor(lo)) return std::pair{1, 0};
      i0 = i1 = int(std::floor(lo));
    } else {
      i0 = int(std::floor(lo));
      i1 = int(std::ceil(hi)) - 1;
    }
    return std::pair{std::max(0, i0), std::min(n - 1, i1)};
  };
  for (const auto& [a, b] : edges) {
    const auto [c0, c1] = open_range(std::min(a.x, b.x), std::max(a.x, b.x), cols);
    for (int c = c0; c <= c1; ++c) {
      double ylo, yhi;
      if (a.x == b.x) {
        ylo = std::min(a.y, b.y), yhi = std::max(a.y, b.y);
      } else {
        const double t0 = std::clamp((c - a.x) / (b.x - a.x), 0.0, 1.0);
        const double t1 = std::clamp((c + 1 - a.x) / (b.x - a.x), 0.0, 1.0);
        const double y0 = a.y + t0 * (b.y - a.y), y1 = a.y + t1 * (b.y - a.y);
        ylo = std::min(y0, y1), yhi = std::max(y0, y1);
      }
      const auto [r0, r1] = open_range(ylo, yhi, rows);
      for (int r = r0; r <= r1; ++r)
        touched[std::size_t(r) * std::size_t(cols) + std::size_t(c)] = 1;
    }
  }
  std::vector<std::uint8_t> cells(g.cell_count(), std::uint8_t(artifacts::Cell::Occupied));
  for (std::size_t i = 0; i < cells.size(); ++i)
    if (inside[i] && !touched[i]) cells[i] = std::uint8_t(artifacts::Cell::Free);
  return artifacts::OccupancyGrid(g, std::move(cells));
}

core::GridGeometry dxf_grid_geometry(const DxfDrawing& d, const std::vector<std::string>& layers,
                                     double resolution_m) {
  core::limits::kCellSize.check(resolution_m, "grid resolution (--res)");
  Vec2 lo{1e300, 1e300}, hi{-1e300, -1e300};
  for (const std::string& n : layers) {
    const auto it = d.layers.find(n);
    if (it == d.layers.end() || !it->second.has_extent()) continue;
    lo = {std::min(lo.x, it->second.min.x), std::min(lo.y, it->second.min.y)};
    hi = {std::max(hi.x, it->second.max.x), std::max(hi.y, it->second.max.y)};
  }
  const std::string& source = d.source;
  // On the lattice of multiples of the cell size, so a drawing in map coordinates gives the
  // cells a print of it gives.
  const Vec2 origin{std::floor(lo.x / resolution_m + 1e-9) * resolution_m,
                    std::floor(lo.y / resolution_m + 1e-9) * resolution_m};
  const double cols = std::max(1.0, std::ceil((hi.x - origin.x) / resolution_m - 1e-9));
  const double rows = std::max(1.0, std::ceil((hi.y - origin.y) / resolution_m - 1e-9));
  if (cols * rows > double(core::GridGeometry::kMaxCells) ||
      std::max(cols, rows) > double(core::GridGeometry::kMaxSide))
    core::fail(source, ": the free space spans ", hi.x - lo.x, " x ", hi.y - lo.y, " m: ", cols,
               " x ", rows, " cells at ", resolution_m, " m is more than a grid holds (",
               core::GridGeometry::kMaxSide, " per side, ", core::GridGeometry::kMaxCells,
               " cells); use a coarser --res or check the units");
  return core::GridGeometry(int(rows), int(cols), resolution_m, origin);
}

}  // namespace floorcast::maptools

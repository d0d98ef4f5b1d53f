#include "floorcast/casters/scene.hpp"

#include <cmath>

#include "floorcast/core/error.hpp"

namespace floorcast::casters {

const char* to_string(Border b) { return b == Border::Wall ? "wall" : "max-range"; }

Border border_from_string(const std::string& s) {
  if (s == "wall") return Border::Wall;
  if (s == "max-range") return Border::MaxRange;
  core::fail("unknown border '", s, "': expected wall or max-range");
}

namespace {

// Blocking state of any cell index, outside included.
struct BlockView {
  const artifacts::OccupancyGrid& grid;
  Border border;
  bool operator()(int row, int col) const {
    if (!grid.geometry().contains({row, col})) return border == Border::Wall;
    return blocks(grid.at({row, col}));
  }
};

// Calls emit(line, from, to) for every maximal run [from, to) of boundary unit edges on each
// horizontal grid line (y = line) and then each vertical one (x = line), in cell units. With
// merge == false every unit edge is its own run.
template <class Emit>
void boundary_runs(const artifacts::OccupancyGrid& grid, Border border, bool merge, Emit&& emit) {
  const BlockView blocked{grid, border};
  const int rows = grid.geometry().rows(), cols = grid.geometry().cols();
  auto scan = [&](int lines, int length, auto&& differs, bool horizontal) {
    for (int line = 0; line <= lines; ++line) {
      int start = -1;
      for (int i = 0; i <= length; ++i) {
        const bool edge = i < length && differs(line, i);
        if (edge && start < 0) start = i;
        if (start >= 0 && (!edge || !merge)) {
          const int end = edge ? i + 1 : i;
          emit(horizontal, line, start, end);
          start = -1;
        }
      }
    }
  };
  // Horizontal line y = r separates row r - 1 (below) from row r (above).
  scan(
      rows, cols, [&](int r, int c) { return blocked(r - 1, c) != blocked(r, c); }, true);
  // Vertical line x = c separates column c - 1 (left) from column c (right).
  scan(
      cols, rows, [&](int c, int r) { return blocked(r, c - 1) != blocked(r, c); }, false);
}

std::vector<Segment> collect(const artifacts::OccupancyGrid& grid, Border border, bool merge) {
  const core::GridGeometry& g = grid.geometry();
  const core::Vec2 o = g.origin_m();
  const double res = g.resolution_m();
  std::vector<Segment> out;
  boundary_runs(grid, border, merge, [&](bool horizontal, int line, int from, int to) {
    if (horizontal)
      out.push_back({{o.x + from * res, o.y + line * res}, {o.x + to * res, o.y + line * res}});
    else
      out.push_back({{o.x + line * res, o.y + from * res}, {o.x + line * res, o.y + to * res}});
  });
  return out;
}

}  // namespace

std::vector<Segment> grid_boundary_segments(const artifacts::OccupancyGrid& grid, Border border) {
  return collect(grid, border, true);
}

std::vector<Segment> grid_boundary_unit_edges(const artifacts::OccupancyGrid& grid, Border border) {
  return collect(grid, border, false);
}

std::vector<Segment> polygon_segments(const std::vector<artifacts::PolygonWithHoles>& polygons,
                                      const core::GridGeometry* outline) {
  std::vector<Segment> out;
  auto ring = [&](const artifacts::Ring& r) {
    for (std::size_t i = 0; i < r.size(); ++i) {
      const core::Vec2 a = r[i], b = r[(i + 1) % r.size()];
      if (!(a == b)) out.push_back({a, b});
    }
  };
  for (const auto& p : polygons) {
    ring(p.outer);
    for (const auto& h : p.holes) ring(h);
  }
  if (outline) {
    const core::Vec2 o = outline->origin_m();
    const double w = outline->width_m(), h = outline->height_m();
    ring({o, {o.x + w, o.y}, {o.x + w, o.y + h}, {o.x, o.y + h}});
  }
  return out;
}

namespace {

// Crossing-number test (even-odd rule) with points on an edge reported separately.
// Returns +1 inside, 0 on the boundary, -1 outside.
int ring_side(const artifacts::Ring& r, core::Vec2 p) {
  bool in = false;
  for (std::size_t i = 0, j = r.size() - 1; i < r.size(); j = i++) {
    const core::Vec2 a = r[j], b = r[i];
    const core::Vec2 e = b - a;
    if (cross(e, p - a) == 0.0 && dot(p - a, p - b) <= 0.0) return 0;
    if ((a.y > p.y) != (b.y > p.y)) {
      const double x = a.x + (p.y - a.y) * e.x / e.y;
      if (p.x < x) in = !in;
    }
  }
  return in ? 1 : -1;
}

}  // namespace

bool inside(const artifacts::PolygonWithHoles& polygon, core::Vec2 p) {
  if (polygon.outer.size() < 3) return false;
  const int outer = ring_side(polygon.outer, p);
  if (outer < 0) return false;
  if (outer == 0) return true;
  for (const auto& h : polygon.holes) {
    if (h.size() < 3) continue;
    const int s = ring_side(h, p);
    if (s == 0) return true;
    if (s > 0) return false;
  }
  return true;
}

bool inside_any(const std::vector<artifacts::PolygonWithHoles>& polygons, core::Vec2 p) {
  for (const auto& poly : polygons)
    if (inside(poly, p)) return true;
  return false;
}

TableLattice table_lattice(const core::GridGeometry& source, double resolution_m) {
  const double src = source.resolution_m();
  if (!std::isfinite(resolution_m) || resolution_m <= 0.0)
    core::fail("table resolution ", resolution_m, " m is invalid: expected a finite length > 0");
  const double ratio = resolution_m / src;
  const double m = std::round(ratio);
  if (ratio < 1.0 - 1e-9)
    core::fail("table resolution ", resolution_m, " m is finer than the grid's ", src,
               " m: the table cannot hold detail the grid does not have; use --res ", src,
               " m or an odd multiple of it");
  if (std::abs(ratio - m) > 1e-6 * m)
    core::fail("table resolution ", resolution_m, " m is not an integer multiple of the grid's ",
               src, " m (ratio ", ratio, "): use an odd multiple such as ", src, ", ", 3 * src,
               " or ", 5 * src, " m");
  const long factor = long(m);
  if (factor % 2 == 0)
    core::fail(
        "table resolution ", resolution_m, " m is an even multiple (", factor, ") of the grid's ",
        src,
        " m: table cell centres would fall on source cell corners; use an odd multiple such as ",
        (factor - 1) * src, " or ", (factor + 1) * src, " m");
  if (factor > source.rows() && factor > source.cols())
    core::fail("table resolution ", resolution_m, " m is coarser than the whole grid (",
               source.rows(), " x ", source.cols(), " cells of ", src, " m)");
  const int f = int(factor);
  const int rows = (source.rows() + f - 1) / f, cols = (source.cols() + f - 1) / f;
  return {core::GridGeometry(rows, cols, src * f, source.origin_m()), f};
}

}  // namespace floorcast::casters

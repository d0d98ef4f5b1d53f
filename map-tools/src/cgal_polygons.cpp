// CGAL translation unit 1 of 2: exact Boolean operations and Minkowski sums.
#include <CGAL/Exact_predicates_exact_constructions_kernel.h>
#include <CGAL/Polygon_2.h>
#include <CGAL/Polygon_set_2.h>
#include <CGAL/Polygon_with_holes_2.h>
#include <CGAL/minkowski_sum_2.h>

#include <algorithm>
#include <cmath>
#include <numbers>

#include "cgal_ops.hpp"
#include "floorcast/core/error.hpp"

namespace floorcast::maptools::cgal {
namespace {

using K = CGAL::Exact_predicates_exact_constructions_kernel;
using Point = K::Point_2;
using Polygon = CGAL::Polygon_2<K>;
using Pwh = CGAL::Polygon_with_holes_2<K>;
using PolySet = CGAL::Polygon_set_2<K>;

Polygon to_cgal(const artifacts::Ring& r, bool ccw) {
  Polygon p;
  for (const core::Vec2& v : r) p.push_back(Point(v.x, v.y));
  if ((p.orientation() == CGAL::COUNTERCLOCKWISE) != ccw) p.reverse_orientation();
  return p;
}

artifacts::Ring to_ring(const Polygon& p) {
  artifacts::Ring r;
  r.reserve(p.size());
  for (auto it = p.vertices_begin(); it != p.vertices_end(); ++it)
    r.push_back({CGAL::to_double(it->x()), CGAL::to_double(it->y())});
  return r;
}

std::vector<artifacts::PolygonWithHoles> to_polygons(const PolySet& s) {
  std::vector<Pwh> parts;
  s.polygons_with_holes(std::back_inserter(parts));
  std::vector<artifacts::PolygonWithHoles> out;
  for (const Pwh& p : parts) {
    if (p.is_unbounded()) continue;
    artifacts::PolygonWithHoles q;
    q.outer = to_ring(p.outer_boundary());
    for (auto h = p.holes_begin(); h != p.holes_end(); ++h) q.holes.push_back(to_ring(*h));
    out.push_back(std::move(q));
  }
  return out;
}

}  // namespace

int disc_sides(double radius_m, double tolerance_m) {
  // Circumscribed n-gon: vertices at radius / cos(pi / n); need radius / cos(pi / n) - radius
  // <= tolerance, i.e. n >= pi / acos(radius / (radius + tolerance)).
  const double n = std::numbers::pi / std::acos(radius_m / (radius_m + tolerance_m));
  // A multiple of 4, so that (with the half-step rotation below) four sides face the axes and
  // axis-parallel walls are eroded by exactly the radius.
  return std::max(8, 4 * int(std::ceil(n / 4 - 1e-9)));
}

FreeSpace build_free_space(const std::optional<artifacts::Ring>& outer,
                           const std::vector<artifacts::Ring>& obstacles, double radius_m,
                           double tolerance_m, const std::vector<artifacts::Ring>& regions) {
  std::vector<Polygon> holes;
  holes.reserve(obstacles.size());
  for (const artifacts::Ring& r : obstacles) holes.push_back(to_cgal(r, true));
  PolySet blocked;
  if (!holes.empty()) blocked.join(holes.begin(), holes.end());

  PolySet drawn;
  if (!regions.empty()) {
    std::vector<Polygon> rooms;
    for (const artifacts::Ring& r : regions) rooms.push_back(to_cgal(r, true));
    drawn.join(rooms.begin(), rooms.end());
  } else if (outer) {
    drawn = PolySet(to_cgal(*outer, true));
  } else {
    // What the obstacles enclose: every hole of their union, as a region.
    std::vector<Pwh> parts;
    blocked.polygons_with_holes(std::back_inserter(parts));
    std::vector<Polygon> enclosed;
    for (const Pwh& p : parts)
      for (auto h = p.holes_begin(); h != p.holes_end(); ++h) {
        Polygon q = *h;
        q.reverse_orientation();
        enclosed.push_back(q);
      }
    if (!enclosed.empty()) drawn.join(enclosed.begin(), enclosed.end());
  }
  if (!holes.empty()) drawn.difference(blocked);
  FreeSpace out;
  out.drawn = to_polygons(drawn);
  if (out.drawn.empty() || radius_m <= 0) {
    out.eroded = out.drawn;
    return out;
  }

  // Everything that is not free, inside a frame wide enough that its dilation cannot reach
  // back into the free space: the frame minus the drawn free space.
  double x0 = 1e300, y0 = 1e300, x1 = -1e300, y1 = -1e300;
  for (const artifacts::PolygonWithHoles& p : out.drawn)
    for (const core::Vec2& v : p.outer) {
      x0 = std::min(x0, v.x), y0 = std::min(y0, v.y), x1 = std::max(x1, v.x),
      y1 = std::max(y1, v.y);
    }
  const double m = 2 * radius_m + 1.0;
  Polygon frame;
  frame.push_back(Point(x0 - m, y0 - m));
  frame.push_back(Point(x1 + m, y0 - m));
  frame.push_back(Point(x1 + m, y1 + m));
  frame.push_back(Point(x0 - m, y1 + m));
  PolySet rest(frame);
  rest.difference(drawn);
  std::vector<Pwh> obstacle_parts;
  rest.polygons_with_holes(std::back_inserter(obstacle_parts));

  const int n = disc_sides(radius_m, tolerance_m);
  const double rv = radius_m / std::cos(std::numbers::pi / n);
  Polygon disc;
  for (int k = 0; k < n; ++k) {
    const double a = 2 * std::numbers::pi * (k + 0.5) / n;
    disc.push_back(Point(rv * std::cos(a), rv * std::sin(a)));
  }
  std::vector<Pwh> grown;
  grown.reserve(obstacle_parts.size());
  for (const Pwh& p : obstacle_parts) grown.push_back(CGAL::minkowski_sum_2(p, disc));
  PolySet near;
  near.join(grown.begin(), grown.end());
  PolySet eroded(frame);
  eroded.difference(near);
  out.eroded = to_polygons(eroded);
  return out;
}

}  // namespace floorcast::maptools::cgal

#include "floorcast/maptools/rings.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "floorcast/core/error.hpp"

namespace floorcast::maptools {

void FitOptions::validate() const {
  if (!std::isfinite(spacing_m) || spacing_m <= 0)
    core::fail("--spacing ", spacing_m, " must be > 0");
  if (!std::isfinite(tolerance_m) || tolerance_m <= 0)
    core::fail("--tolerance ", tolerance_m, " must be > 0");
  if (!std::isfinite(close_tolerance_m) || close_tolerance_m < 0)
    core::fail("close tolerance ", close_tolerance_m, " must be >= 0");
}

double signed_area(const artifacts::Ring& r) {
  double a = 0;
  for (std::size_t i = 0, n = r.size(); i < n; ++i) a += cross(r[i], r[(i + 1) % n]);
  return a / 2;
}

std::vector<core::Vec2> arc_points(core::Vec2 p0, core::Vec2 p1, double bulge, double spacing_m,
                                   double tolerance_m) {
  if (bulge == 0) return {};
  const double theta = 4.0 * std::atan(bulge);  // signed included angle
  const core::Vec2 d = p1 - p0;
  const double c = norm(d);
  if (c == 0) return {};
  const double radius = c / (2.0 * std::sin(std::abs(theta) / 2.0));
  // Centre: from the chord's midpoint along its left normal by (c/2) / tan(theta/2); the sign
  // of theta puts it left (counter-clockwise) or right, and past pi it flips side.
  const core::Vec2 mid = 0.5 * (p0 + p1);
  const core::Vec2 left{-d.y / c, d.x / c};
  const core::Vec2 centre = mid + ((c / 2.0) / std::tan(theta / 2.0)) * left;
  // Segments: by node spacing (arc length) and by sagitta R (1 - cos(phi/2)) <= tolerance.
  int n = int(std::ceil(std::abs(theta) * radius / spacing_m - 1e-9));
  if (tolerance_m < radius) {
    const double max_step = 2.0 * std::acos(1.0 - tolerance_m / radius);
    n = std::max(n, int(std::ceil(std::abs(theta) / max_step - 1e-9)));
  }
  n = std::clamp(n, 1, 100000);
  const double a0 = std::atan2(p0.y - centre.y, p0.x - centre.x);
  std::vector<core::Vec2> out;
  for (int k = 1; k < n; ++k) {
    const double a = a0 + theta * k / n;
    out.push_back({centre.x + radius * std::cos(a), centre.y + radius * std::sin(a)});
  }
  return out;
}

namespace {

double point_segment_distance(core::Vec2 p, core::Vec2 a, core::Vec2 b) {
  const core::Vec2 ab = b - a;
  const double len2 = dot(ab, ab);
  double t = len2 > 0 ? dot(p - a, ab) / len2 : 0;
  t = std::clamp(t, 0.0, 1.0);
  return norm(p - (a + t * ab));
}

void dp(const std::vector<core::Vec2>& c, std::size_t i, std::size_t j, double tol,
        std::vector<char>& keep) {
  if (j <= i + 1) return;
  double worst = -1;
  std::size_t at = i;
  for (std::size_t k = i + 1; k < j; ++k) {
    const double d = point_segment_distance(c[k], c[i], c[j]);
    if (d > worst) worst = d, at = k;
  }
  if (worst > tol) {
    keep[at] = 1;
    dp(c, i, at, tol, keep);
    dp(c, at, j, tol, keep);
  }
}

int orientation(core::Vec2 a, core::Vec2 b, core::Vec2 c) {
  const double v = cross(b - a, c - a);
  return v > 0 ? 1 : v < 0 ? -1 : 0;
}
bool on_segment(core::Vec2 a, core::Vec2 b, core::Vec2 p) {
  return std::min(a.x, b.x) <= p.x && p.x <= std::max(a.x, b.x) && std::min(a.y, b.y) <= p.y &&
         p.y <= std::max(a.y, b.y);
}
bool segments_touch(core::Vec2 a, core::Vec2 b, core::Vec2 c, core::Vec2 d) {
  const int o1 = orientation(a, b, c), o2 = orientation(a, b, d), o3 = orientation(c, d, a),
            o4 = orientation(c, d, b);
  if (o1 != o2 && o3 != o4) return true;
  return (o1 == 0 && on_segment(a, b, c)) || (o2 == 0 && on_segment(a, b, d)) ||
         (o3 == 0 && on_segment(c, d, a)) || (o4 == 0 && on_segment(c, d, b));
}
core::Vec2 crossing_point(core::Vec2 a, core::Vec2 b, core::Vec2 c, core::Vec2 d) {
  const double den = cross(b - a, d - c);
  if (den == 0) return on_segment(a, b, c) ? c : d;
  const double t = cross(c - a, d - c) / den;
  return a + t * (b - a);
}

}  // namespace

std::vector<core::Vec2> simplify_chain(const std::vector<core::Vec2>& chain, double tolerance_m) {
  if (chain.size() <= 2) return chain;
  std::vector<char> keep(chain.size(), 0);
  keep.front() = keep.back() = 1;
  dp(chain, 0, chain.size() - 1, tolerance_m, keep);
  std::vector<core::Vec2> out;
  for (std::size_t i = 0; i < chain.size(); ++i)
    if (keep[i]) out.push_back(chain[i]);
  return out;
}

std::optional<SelfIntersection> find_self_intersection(const artifacts::Ring& r) {
  const std::size_t n = r.size();
  for (std::size_t i = 0; i < n; ++i) {
    const core::Vec2 a = r[i], b = r[(i + 1) % n];
    const double ax0 = std::min(a.x, b.x), ax1 = std::max(a.x, b.x), ay0 = std::min(a.y, b.y),
                 ay1 = std::max(a.y, b.y);
    for (std::size_t j = i + 1; j < n; ++j) {
      if (j == i + 1 || (i == 0 && j == n - 1)) continue;  // adjacent edges share a vertex
      const core::Vec2 c = r[j], d = r[(j + 1) % n];
      if (std::max(c.x, d.x) < ax0 || std::min(c.x, d.x) > ax1 || std::max(c.y, d.y) < ay0 ||
          std::min(c.y, d.y) > ay1)
        continue;
      if (segments_touch(a, b, c, d)) return SelfIntersection{i, j, crossing_point(a, b, c, d)};
    }
  }
  return std::nullopt;
}

NamedRing fit_ring(const Polyline& pl, const FitOptions& opt, const std::string& source) {
  const int line = pl.lines.empty() ? 0 : pl.lines.front();
  const std::string where = core::str_cat(source, ":", line, ": polyline ", pl.id);
  // 1. Merge a closing vertex, then expand arcs (the bulge of the last vertex runs back to
  //    the first: the ring is closed).
  std::vector<core::Vec2> pts = pl.points;
  std::vector<double> bulges = pl.bulges;
  bulges.resize(pts.size(), 0.0);
  if (pts.size() >= 2 && norm(pts.back() - pts.front()) <= opt.close_tolerance_m) {
    pts.pop_back();
    bulges.pop_back();
  }
  std::vector<core::Vec2> dense;
  std::vector<char> from_arc;
  for (std::size_t i = 0; i < pts.size(); ++i) {
    dense.push_back(pts[i]);
    from_arc.push_back(0);
    for (const core::Vec2& q :
         arc_points(pts[i], pts[(i + 1) % pts.size()], bulges[i], opt.spacing_m, opt.tolerance_m)) {
      dense.push_back(q);
      from_arc.push_back(1);
    }
  }
  // 2. Drop duplicate consecutive vertices (CAD exports repeat corners).
  artifacts::Ring ring;
  std::vector<char> arc;
  for (std::size_t i = 0; i < dense.size(); ++i)
    if (ring.empty() || norm(dense[i] - ring.back()) > 1e-6) {
      ring.push_back(dense[i]);
      arc.push_back(from_arc[i]);
    }
  while (ring.size() > 1 && norm(ring.back() - ring.front()) <= 1e-6) {
    ring.pop_back();
    arc.pop_back();
  }
  if (ring.size() < 3)
    core::fail(where, " has ", ring.size(), " distinct point", ring.size() == 1 ? "" : "s",
               ": a ring needs at least 3");
  // 3. Simplify densely sampled runs (consecutive segments shorter than the node spacing) within
  //    the tolerance; corners between long segments, and arc nodes, stay as they are.
  const std::size_t n = ring.size();
  std::vector<char> anchor(n, 0);
  for (std::size_t i = 0; i < n; ++i) {
    const double in = norm(ring[i] - ring[(i + n - 1) % n]),
                 out = norm(ring[(i + 1) % n] - ring[i]);
    anchor[i] = arc[i] || in >= opt.spacing_m || out >= opt.spacing_m;
  }
  std::size_t start = 0;
  while (start < n && !anchor[start]) ++start;
  if (start == n) {
    // The whole ring is one dense curve: anchor at vertex 0 and the vertex farthest from it.
    std::size_t far = 0;
    for (std::size_t i = 1; i < n; ++i)
      if (norm(ring[i] - ring[0]) > norm(ring[far] - ring[0])) far = i;
    anchor[0] = anchor[far] = 1;
    start = 0;
  }
  artifacts::Ring fitted;
  std::size_t i = start;
  do {
    std::vector<core::Vec2> chain{ring[i]};
    std::size_t j = (i + 1) % n;
    while (!anchor[j]) {
      chain.push_back(ring[j]);
      j = (j + 1) % n;
    }
    chain.push_back(ring[j]);
    const auto simple = simplify_chain(chain, opt.tolerance_m);
    fitted.insert(fitted.end(), simple.begin(), simple.end() - 1);
    i = j;
  } while (i != start);
  if (fitted.size() < 3) fitted = ring;
  // 4. Validity and orientation.
  if (const auto x = find_self_intersection(fitted)) {
    const std::size_t m = fitted.size();
    core::fail(where, " intersects itself at (", x->point.x, ", ", x->point.y, "): edge (",
               fitted[x->edge_a].x, ", ", fitted[x->edge_a].y, ")-(", fitted[(x->edge_a + 1) % m].x,
               ", ", fitted[(x->edge_a + 1) % m].y, ") meets edge (", fitted[x->edge_b].x, ", ",
               fitted[x->edge_b].y, ")-(", fitted[(x->edge_b + 1) % m].x, ", ",
               fitted[(x->edge_b + 1) % m].y, "); a ring must be simple");
  }
  const double area = signed_area(fitted);
  if (std::abs(area) < 1e-12) core::fail(where, " encloses no area (all points on a line)");
  if (area < 0) std::reverse(fitted.begin(), fitted.end());
  return {pl.id, line, std::move(fitted)};
}

}  // namespace floorcast::maptools

#include "floorcast/maptools/rings.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "floorcast/core/error.hpp"
#include "floorcast/maptools/bounds.hpp"

namespace floorcast::maptools {

void FitOptions::validate() const {
  bounds::kSpacing.check(spacing_m, "--spacing");
  bounds::kTolerance.check(tolerance_m, "--tolerance");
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
  // The bulge is bounded (bounds::kBulge), so theta < 2 pi and the radius is finite; a node count
  // past the vertex budget is refused by the caller rather than silently capped.
  n = std::max(n, 1);
  if (double(n) > double(bounds::kMaxDenseVertices))
    core::fail("an arc of radius ", radius, " m and ", std::abs(theta) * 180 / std::numbers::pi,
               " deg needs ", n, " nodes at spacing ", spacing_m, " m, more than the ",
               bounds::kMaxDenseVertices, " vertices a polyline file may have");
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

// Iterative (an explicit stack of spans): a chain of 200 000 vertices recursed as deep as it is
// long would overflow the thread's stack.
void dp(const std::vector<core::Vec2>& c, std::size_t first, std::size_t last, double tol,
        std::vector<char>& keep) {
  std::vector<std::pair<std::size_t, std::size_t>> spans{{first, last}};
  while (!spans.empty()) {
    const auto [i, j] = spans.back();
    spans.pop_back();
    if (j <= i + 1) continue;
    double worst = -1;
    std::size_t at = i;
    for (std::size_t k = i + 1; k < j; ++k) {
      const double d = point_segment_distance(c[k], c[i], c[j]);
      if (d > worst) worst = d, at = k;
    }
    if (worst > tol) {
      keep[at] = 1;
      spans.emplace_back(i, at);
      spans.emplace_back(at, j);
    }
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
  // Sort and sweep (the broad phase of Baraff 1992): edges ordered by their least x; each is
  // tested only against the edges that start within its x extent, after a y-extent rejection.
  // O(n log n + pairs overlapping in x), so a 200 000-vertex ring is checked in milliseconds
  // where all pairs took minutes. The pair reported is the least (edge_a, edge_b) that touches,
  // as an all-pairs scan would find it first.
  const std::size_t n = r.size();
  struct Box {
    double x0, x1, y0, y1;
  };
  std::vector<Box> box(n);
  std::vector<std::size_t> order(n);
  for (std::size_t i = 0; i < n; ++i) {
    const core::Vec2 a = r[i], b = r[(i + 1) % n];
    box[i] = {std::min(a.x, b.x), std::max(a.x, b.x), std::min(a.y, b.y), std::max(a.y, b.y)};
    order[i] = i;
  }
  std::sort(order.begin(), order.end(), [&](std::size_t p, std::size_t q) {
    return box[p].x0 < box[q].x0 || (box[p].x0 == box[q].x0 && p < q);
  });
  std::optional<SelfIntersection> best;
  for (std::size_t s = 0; s < n; ++s) {
    const std::size_t e = order[s];
    const Box& be = box[e];
    for (std::size_t t = s + 1; t < n && box[order[t]].x0 <= be.x1; ++t) {
      const std::size_t f = order[t];
      const std::size_t i = std::min(e, f), j = std::max(e, f);
      if (j == i + 1 || (i == 0 && j == n - 1)) continue;  // adjacent edges share a vertex
      const Box& bf = box[f];
      if (bf.y1 < be.y0 || bf.y0 > be.y1) continue;
      if (best && (i > best->edge_a || (i == best->edge_a && j >= best->edge_b))) continue;
      const core::Vec2 a = r[i], b = r[(i + 1) % n], c = r[j], d = r[(j + 1) % n];
      if (segments_touch(a, b, c, d)) best = SelfIntersection{i, j, crossing_point(a, b, c, d)};
    }
  }
  return best;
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
    std::vector<core::Vec2> arc_nodes;
    try {
      arc_nodes =
          arc_points(pts[i], pts[(i + 1) % pts.size()], bulges[i], opt.spacing_m, opt.tolerance_m);
    } catch (const core::Error& e) {
      core::fail(source, ":", i < pl.lines.size() ? pl.lines[i] : line, ": polyline ", pl.id,
                 ": bulge ", bulges[i], ": ", e.what());
    }
    for (const core::Vec2& q : arc_nodes) {
      dense.push_back(q);
      from_arc.push_back(1);
    }
    if (dense.size() > bounds::kMaxDenseVertices)
      core::fail(where, " has more than ", bounds::kMaxDenseVertices,
                 " vertices once its arcs are sampled (the limit of a polyline file)");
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
  // 3. Simplify the runs between arc nodes within the tolerance (Douglas-Peucker): a CAD
  //    export samples curves densely (a 3 km circle at 10 cm is 200 000 vertices, 1 300 within
  //    1 cm), and the exact Boolean stage costs grow with every vertex it is given. A corner
  //    deviating more than the tolerance from its neighbours' chord stays; arc nodes, placed by
  //    spacing and tolerance already, stay as they are.
  const std::size_t n = ring.size();
  std::vector<char> anchor(arc.begin(), arc.end());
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
  // 4. Validity and orientation. Simplification can make two close runs cross (a thin wall
  //    drawn as one ring): then the ring as drawn is kept if it is simple.
  auto x = find_self_intersection(fitted);
  if (x && fitted.size() != ring.size() && !find_self_intersection(ring)) {
    fitted = ring;
    x.reset();
  }
  if (x) {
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

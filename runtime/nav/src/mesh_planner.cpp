#include "floorcast/nav/mesh_planner.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <queue>

#include "floorcast/core/error.hpp"

namespace floorcast::nav {

core::Vec2 closest_on_segment(core::Vec2 p, core::Vec2 a, core::Vec2 b) {
  const core::Vec2 ab = b - a;
  const double len2 = dot(ab, ab);
  if (len2 <= 0.0) return a;
  const double t = std::clamp(dot(p - a, ab) / len2, 0.0, 1.0);
  return a + t * ab;
}

double path_length(const std::vector<core::Vec2>& points) {
  double l = 0.0;
  for (std::size_t i = 1; i < points.size(); ++i) l += norm(points[i] - points[i - 1]);
  return l;
}

namespace {

constexpr int kMaxBucketSide = 1024;

// Inside or on the boundary of the counter-clockwise triangle abc, with a tolerance relative
// to the edge lengths so that points on a shared edge are found in one of its two triangles.
bool in_triangle(core::Vec2 p, core::Vec2 a, core::Vec2 b, core::Vec2 c) {
  const double eps = 1e-12;
  return cross(b - a, p - a) >= -eps * norm(b - a) && cross(c - b, p - b) >= -eps * norm(c - b) &&
         cross(a - c, p - c) >= -eps * norm(a - c);
}

// The point x of segment ab minimising |c - x| + |x - q|: where the straight line from c to q
// (or to q mirrored in ab, when both lie on one side) crosses ab, clamped to the segment. A*
// charges the corridor with the polyline through these points, a far better estimate of the
// funnel's length than edge midpoints on the long thin triangles a CDT makes.
core::Vec2 crossing_point(core::Vec2 c, core::Vec2 q, core::Vec2 a, core::Vec2 b) {
  const core::Vec2 ab = b - a;
  const core::Vec2 n{-ab.y, ab.x};
  const double n2 = dot(n, n);
  if (n2 <= 0.0) return a;
  const double sc = dot(c - a, n), sq = dot(q - a, n);
  if ((sc >= 0) == (sq >= 0)) q = q - (2.0 * sq / n2) * n;
  const core::Vec2 d = q - c;
  const double den = cross(ab, d);
  double t = 0.5;
  if (std::abs(den) > 1e-15) t = cross(c - a, d) / den;
  return a + std::clamp(t, 0.0, 1.0) * ab;
}

}  // namespace

MeshPlanner::MeshPlanner(artifacts::NavMesh mesh) : mesh_(std::move(mesh)) {
  mesh_.validate();
  const auto& V = mesh_.vertices;
  const auto& T = mesh_.triangles;
  if (T.empty()) return;
  lo_ = hi_ = V[std::size_t(T[0][0])];
  for (const auto& t : T)
    for (int k = 0; k < 3; ++k) {
      const core::Vec2 p = V[std::size_t(t[k])];
      lo_ = {std::min(lo_.x, p.x), std::min(lo_.y, p.y)};
      hi_ = {std::max(hi_.x, p.x), std::max(hi_.y, p.y)};
    }
  const double w = std::max(hi_.x - lo_.x, 1e-6), h = std::max(hi_.y - lo_.y, 1e-6);
  // About two triangles per bucket on average, never more than kMaxBucketSide a side.
  bucket_m_ =
      std::max({std::sqrt(w * h / double(T.size()) * 2.0), w / kMaxBucketSide, h / kMaxBucketSide});
  bucket_cols_ = std::max(1, int(std::ceil(w / bucket_m_)));
  bucket_rows_ = std::max(1, int(std::ceil(h / bucket_m_)));
  const std::size_t nb = std::size_t(bucket_cols_) * std::size_t(bucket_rows_);
  std::vector<std::int32_t> count(nb + 1, 0);
  auto range_of = [&](const std::array<std::int32_t, 3>& t, int& c0, int& c1, int& r0, int& r1) {
    core::Vec2 a = V[std::size_t(t[0])], b = a;
    for (int k = 1; k < 3; ++k) {
      const core::Vec2 p = V[std::size_t(t[k])];
      a = {std::min(a.x, p.x), std::min(a.y, p.y)};
      b = {std::max(b.x, p.x), std::max(b.y, p.y)};
    }
    c0 = std::clamp(int((a.x - lo_.x) / bucket_m_), 0, bucket_cols_ - 1);
    c1 = std::clamp(int((b.x - lo_.x) / bucket_m_), 0, bucket_cols_ - 1);
    r0 = std::clamp(int((a.y - lo_.y) / bucket_m_), 0, bucket_rows_ - 1);
    r1 = std::clamp(int((b.y - lo_.y) / bucket_m_), 0, bucket_rows_ - 1);
  };
  for (const auto& t : T) {
    int c0, c1, r0, r1;
    range_of(t, c0, c1, r0, r1);
    for (int r = r0; r <= r1; ++r)
      for (int c = c0; c <= c1; ++c) ++count[std::size_t(r) * bucket_cols_ + c + 1];
  }
  for (std::size_t b = 0; b < nb; ++b) count[b + 1] += count[b];
  bucket_start_ = count;
  bucket_items_.assign(std::size_t(count[nb]), 0);
  std::vector<std::int32_t> fill(count.begin(), count.end() - 1);
  for (std::size_t i = 0; i < T.size(); ++i) {
    int c0, c1, r0, r1;
    range_of(T[i], c0, c1, r0, r1);
    for (int r = r0; r <= r1; ++r)
      for (int c = c0; c <= c1; ++c)
        bucket_items_[std::size_t(fill[std::size_t(r) * bucket_cols_ + c]++)] = std::int32_t(i);
  }
  for (std::size_t i = 0; i < T.size(); ++i)
    for (int k = 0; k < 3; ++k)
      if (mesh_.adjacency[i][k] < 0) boundary_.emplace_back(std::int32_t(i), k);
  // Regions by flood fill over the adjacency.
  region_.assign(T.size(), -1);
  std::vector<int> stack;
  for (std::size_t s = 0; s < T.size(); ++s) {
    if (region_[s] >= 0) continue;
    region_[s] = region_count_;
    stack.push_back(int(s));
    while (!stack.empty()) {
      const int t = stack.back();
      stack.pop_back();
      for (const int n : mesh_.adjacency[std::size_t(t)])
        if (n >= 0 && region_[std::size_t(n)] < 0) {
          region_[std::size_t(n)] = region_count_;
          stack.push_back(n);
        }
    }
    ++region_count_;
  }
}

int MeshPlanner::triangle_at(core::Vec2 p) const {
  if (mesh_.triangles.empty() || !(p.x >= lo_.x && p.x <= hi_.x && p.y >= lo_.y && p.y <= hi_.y))
    return -1;
  const int c = std::clamp(int((p.x - lo_.x) / bucket_m_), 0, bucket_cols_ - 1);
  const int r = std::clamp(int((p.y - lo_.y) / bucket_m_), 0, bucket_rows_ - 1);
  const std::size_t b = std::size_t(r) * bucket_cols_ + c;
  const auto& V = mesh_.vertices;
  for (auto i = bucket_start_[b]; i < bucket_start_[b + 1]; ++i) {
    const auto& t = mesh_.triangles[std::size_t(bucket_items_[std::size_t(i)])];
    if (in_triangle(p, V[std::size_t(t[0])], V[std::size_t(t[1])], V[std::size_t(t[2])]))
      return bucket_items_[std::size_t(i)];
  }
  return -1;
}

MeshLocation MeshPlanner::locate(core::Vec2 p) const {
  if (mesh_.triangles.empty()) core::fail("navmesh of module ", mesh_.module, " has no triangles");
  if (const int t = triangle_at(p); t >= 0) return {t, p, 0.0};
  MeshLocation best{-1, {}, std::numeric_limits<double>::infinity()};
  const auto& V = mesh_.vertices;
  for (const auto& [t, k] : boundary_) {
    const auto& tri = mesh_.triangles[std::size_t(t)];
    const core::Vec2 q =
        closest_on_segment(p, V[std::size_t(tri[k])], V[std::size_t(tri[(k + 1) % 3])]);
    const double d = norm(q - p);
    if (d < best.distance_m) best = {t, q, d};
  }
  return best;
}

MeshLocation MeshPlanner::locate_within(core::Vec2 p, double tolerance_m,
                                        const std::string& what) const {
  const MeshLocation loc = locate(p);
  if (loc.distance_m > tolerance_m)
    core::fail(
        what, " (", p.x, ", ", p.y, ") in module ", mesh_.module,
        " is not reachable (inside an obstacle or off the map): the nearest reachable point is (",
        loc.point.x, ", ", loc.point.y, "), ", loc.distance_m, " m away (tolerance ", tolerance_m,
        " m)");
  return loc;
}

bool MeshPlanner::line_of_sight(int from_triangle, core::Vec2 p, core::Vec2 q,
                                const TriangleMask& blocked) const {
  // Walk the triangles the segment pq crosses (Devillers et al. 2002, "straight walk"); false
  // when it leaves the mesh or would enter a blocked triangle. Segments through a vertex or
  // along an edge are decided by the signs, so a grazing segment is in sight.
  const auto& V = mesh_.vertices;
  int t = from_triangle, prev = -1;
  for (std::size_t steps = 0; steps <= mesh_.triangles.size(); ++steps) {
    const auto& tri = mesh_.triangles[std::size_t(t)];
    const core::Vec2 a = V[std::size_t(tri[0])], b = V[std::size_t(tri[1])],
                     c = V[std::size_t(tri[2])];
    if (in_triangle(q, a, b, c)) return true;
    int next = -1;
    for (int k = 0; k < 3; ++k) {
      const int nb = mesh_.adjacency[std::size_t(t)][k];
      if (nb == prev && prev >= 0) continue;
      const core::Vec2 u = V[std::size_t(tri[k])], v = V[std::size_t(tri[(k + 1) % 3])];
      if (cross(v - u, q - u) >= 0.0) continue;  // q not beyond this edge
      const double ou = cross(q - p, u - p), ov = cross(q - p, v - p);
      // The segment leaves through (u, v); through a vertex it leaves through both edges at
      // it, and a boundary edge among them must not end a walk the other edge continues.
      if (ou <= 0.0 && ov >= 0.0 && nb >= 0 && (blocked.empty() || !blocked[std::size_t(nb)])) {
        next = nb;
        break;
      }
    }
    if (next < 0) return false;
    prev = t;
    t = next;
  }
  return false;
}

std::optional<std::vector<int>> MeshPlanner::corridor(const MeshLocation& from,
                                                      const MeshLocation& to,
                                                      const TriangleMask& blocked) const {
  const std::size_t n = mesh_.triangles.size();
  auto is_blocked = [&](int t) { return !blocked.empty() && blocked[std::size_t(t)] != 0; };
  if (from.triangle == to.triangle) return std::vector<int>{from.triangle};
  if (region_of(from.triangle) != region_of(to.triangle)) return std::nullopt;
  // A* (Hart, Nilsson & Raphael 1968) over triangles, charged Theta*-style (Nash et al. 2007):
  // each triangle is entered at a point x of its entry edge, reached in a straight line from
  // an "apex", the farthest point back along the search tree that sees x across the mesh.
  // g(x) = g(apex) + |apex - x| is then close to the geodesic distance, which a chain of edge
  // points is not on the long thin triangles of a CDT; h: the straight distance to the goal.
  std::vector<double> g(n, std::numeric_limits<double>::infinity());
  std::vector<core::Vec2> at(n), apex(n);
  std::vector<double> apex_g(n, 0.0);
  std::vector<int> parent(n, -1), apex_tri(n, -1);
  std::vector<std::uint8_t> closed(n, 0);
  using Item = std::pair<double, int>;
  std::priority_queue<Item, std::vector<Item>, std::greater<>> open;
  const core::Vec2 goal = to.point;
  const std::size_t s0 = std::size_t(from.triangle);
  g[s0] = 0.0;
  at[s0] = apex[s0] = from.point;
  apex_tri[s0] = from.triangle;
  open.emplace(norm(goal - from.point), from.triangle);
  const auto& V = mesh_.vertices;
  while (!open.empty()) {
    const int t = open.top().second;
    open.pop();
    const std::size_t ts = std::size_t(t);
    if (closed[ts]) continue;
    closed[ts] = 1;
    if (t == to.triangle) {
      std::vector<int> out;
      for (int c = t; c >= 0; c = parent[std::size_t(c)]) out.push_back(c);
      std::reverse(out.begin(), out.end());
      return out;
    }
    const auto& tri = mesh_.triangles[ts];
    for (int k = 0; k < 3; ++k) {
      const int nb = mesh_.adjacency[ts][k];
      if (nb < 0 || closed[std::size_t(nb)] || is_blocked(nb)) continue;
      const core::Vec2 a = V[std::size_t(tri[k])], b = V[std::size_t(tri[(k + 1) % 3])];
      core::Vec2 x = crossing_point(apex[ts], goal, a, b);
      core::Vec2 ap = apex[ts];
      double ag = apex_g[ts];
      int atri = apex_tri[ts];
      if (!line_of_sight(atri, ap, x, blocked)) {
        // The apex does not see across this edge: the path bends here, at the entry point.
        ap = at[ts];
        ag = g[ts];
        atri = t;
        x = crossing_point(ap, goal, a, b);
      }
      const double gn = ag + norm(x - ap);
      const std::size_t ns = std::size_t(nb);
      if (gn < g[ns]) {
        g[ns] = gn;
        at[ns] = x;
        apex[ns] = ap;
        apex_g[ns] = ag;
        apex_tri[ns] = atri;
        parent[ns] = t;
        open.emplace(gn + norm(goal - x), nb);
      }
    }
  }
  return std::nullopt;
}

MeshPath MeshPlanner::funnel(const std::vector<int>& corr, core::Vec2 from, core::Vec2 to) const {
  // The portals (left, right) crossed by the corridor, as seen travelling along it. A
  // counter-clockwise triangle has its interior left of edge v[k] -> v[k+1], so leaving across
  // that edge, v[k+1] is on the left and v[k] on the right.
  const auto& V = mesh_.vertices;
  std::vector<std::pair<core::Vec2, core::Vec2>> portals;
  portals.reserve(corr.size() + 1);
  portals.emplace_back(from, from);
  for (std::size_t i = 0; i + 1 < corr.size(); ++i) {
    const auto& tri = mesh_.triangles[std::size_t(corr[i])];
    const auto& adj = mesh_.adjacency[std::size_t(corr[i])];
    int k = 0;
    while (k < 3 && adj[k] != corr[i + 1]) ++k;
    if (k == 3)
      core::fail("navmesh: corridor triangles ", corr[i], " and ", corr[i + 1], " not adjacent");
    portals.emplace_back(V[std::size_t(tri[(k + 1) % 3])], V[std::size_t(tri[k])]);
  }
  portals.emplace_back(to, to);
  // A start or goal on a corridor edge (a mesh edge or vertex) would open the funnel to a
  // straight angle, which its side tests cannot narrow: the portals through the end point
  // itself are not crossed, so they go.
  auto on = [](core::Vec2 p, const std::pair<core::Vec2, core::Vec2>& e) {
    const core::Vec2 d = e.first - e.second;
    const double l2 = dot(d, d);
    return std::abs(cross(d, p - e.second)) <= 1e-12 * l2 && dot(p - e.second, d) >= -1e-12 * l2 &&
           dot(p - e.first, d) <= 1e-12 * l2;
  };
  while (portals.size() > 2 && on(from, portals[1])) portals.erase(portals.begin() + 1);
  while (portals.size() > 2 && on(to, portals[portals.size() - 2]))
    portals.erase(portals.end() - 2);

  // The "simple stupid funnel" (Mononen 2010), a linear-time form of the funnel algorithm of
  // Lee & Preparata (1984) / Chazelle (1982): keep the apex and the two funnel sides; a portal
  // end that narrows a side moves it, one that crosses the other side makes that side's end
  // the next corner of the path and restarts the funnel from it.
  MeshPath out;
  out.points.push_back(from);
  core::Vec2 apex = from, left = from, right = from;
  std::size_t apex_i = 0, left_i = 0, right_i = 0;
  for (std::size_t i = 1; i < portals.size(); ++i) {
    const core::Vec2 l = portals[i].first, r = portals[i].second;
    if (cross(right - apex, r - apex) >= 0.0) {  // r does not widen the right side
      if (apex == right || cross(left - apex, r - apex) < 0.0) {
        right = r;
        right_i = i;
      } else {  // r crosses the left side: the left end is a corner
        out.points.push_back(left);
        apex = left;
        apex_i = left_i;
        right = left = apex;
        right_i = left_i = apex_i;
        i = apex_i;
        continue;
      }
    }
    if (cross(left - apex, l - apex) <= 0.0) {  // l does not widen the left side
      if (apex == left || cross(right - apex, l - apex) > 0.0) {
        left = l;
        left_i = i;
      } else {  // l crosses the right side: the right end is a corner
        out.points.push_back(right);
        apex = right;
        apex_i = right_i;
        right = left = apex;
        right_i = left_i = apex_i;
        i = apex_i;
        continue;
      }
    }
  }
  if (!(out.points.back() == to)) out.points.push_back(to);
  // artifacts::Portal ends on the straight line between two corners (collinear mesh vertices,
  // common along drawn walls) are not bends: drop them and repeated points.
  std::vector<core::Vec2> kept{out.points.front()};
  for (std::size_t i = 1; i < out.points.size(); ++i) {
    const core::Vec2 p = out.points[i];
    if (p == kept.back()) continue;
    if (kept.size() >= 2) {
      const core::Vec2 a = kept[kept.size() - 2], b = kept.back();
      if (std::abs(cross(b - a, p - b)) <= 1e-12 * norm(b - a) * norm(p - b) &&
          dot(b - a, p - b) > 0.0)
        kept.pop_back();
    }
    kept.push_back(p);
  }
  out.points = std::move(kept);
  out.length_m = path_length(out.points);
  return out;
}

void MeshPlanner::shortcut(MeshPath& path, int from_triangle, const TriangleMask& blocked) const {
  // The funnel is optimal within its corridor; A*'s corridor may pass an obstacle on a
  // slightly worse side near the goal. Greedy shortcuts over the whole mesh (any straight
  // segment the mesh holds is collision-free) replace a run of corners by the farthest corner
  // that is in sight, which only ever shortens the path.
  auto& P = path.points;
  if (P.size() <= 2) return;
  std::vector<core::Vec2> out{P.front()};
  std::size_t i = 0;
  int tri = from_triangle;
  while (i + 1 < P.size()) {
    std::size_t j = P.size() - 1;
    while (j > i + 1 && !line_of_sight(tri, P[i], P[j], blocked)) --j;
    out.push_back(P[j]);
    i = j;
    if (i + 1 < P.size()) {
      tri = triangle_at(P[i]);
      if (tri < 0) {  // a corner not found by the index (rounding): keep the rest as it is
        out.insert(out.end(), P.begin() + std::ptrdiff_t(i) + 1, P.end());
        break;
      }
    }
  }
  P = std::move(out);
  path.length_m = path_length(P);
}

std::optional<MeshPath> MeshPlanner::path(const MeshLocation& from, const MeshLocation& to,
                                          const TriangleMask& blocked) const {
  if (from.triangle < 0 || to.triangle < 0 ||
      std::size_t(from.triangle) >= mesh_.triangles.size() ||
      std::size_t(to.triangle) >= mesh_.triangles.size())
    core::fail("navmesh path: a location outside module ", mesh_.module, "'s mesh");
  if (!blocked.empty() && blocked.size() != mesh_.triangles.size())
    core::fail("navmesh path: blocked mask has ", blocked.size(), " entries, the mesh ",
               mesh_.triangles.size(), " triangles");
  // The crossing-point metric depends on the direction of travel, so the search runs both
  // ways and keeps the shorter funnel: the second corridor fixes most of the cases where the
  // first went around an obstacle on the longer side.
  auto fwd = corridor(from, to, blocked);
  if (!fwd) return std::nullopt;
  MeshPath best = funnel(*fwd, from.point, to.point);
  shortcut(best, from.triangle, blocked);
  if (auto bwd = corridor(to, from, blocked);
      bwd && *bwd != std::vector<int>(fwd->rbegin(), fwd->rend())) {
    std::reverse(bwd->begin(), bwd->end());
    MeshPath other = funnel(*bwd, from.point, to.point);
    shortcut(other, from.triangle, blocked);
    if (other.length_m < best.length_m) best = std::move(other);
  }
  return best;
}

}  // namespace floorcast::nav

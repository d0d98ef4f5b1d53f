#pragma once
// Test-only helpers for floorcast::nav: navigation meshes built by hand (a room of square cells
// with rectangular pillars, each cell two triangles), the free-space checks (point in the
// eroded polygons, segment crossing no polygon edge) and the slow oracle: the exact shortest
// path among polygons with holes by visibility graph + Dijkstra (de Berg et al.,
// "Computational Geometry", 3rd ed. 2008, ch. 15).
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <map>
#include <queue>
#include <random>
#include <utility>
#include <vector>

#include "floorcast/artifacts/navmesh.hpp"

namespace floorcast::nav_testing {

struct CellBox {
  int col0, row0, col1, row1;  // inclusive cell ranges
};

// A cols x rows room of `cell_m` cells with the pillars `holes` (cells inside are removed),
// map frame origin at `origin`. eroded = free_space = the room minus the pillars.
inline artifacts::NavMesh grid_mesh(int cols, int rows, double cell_m,
                                    const std::vector<CellBox>& holes, core::Vec2 origin = {},
                                    std::uint32_t diagonal_seed = 1, int module = 0) {
  auto blocked = [&](int c, int r) {
    for (const auto& h : holes)
      if (c >= h.col0 && c <= h.col1 && r >= h.row0 && r <= h.row1) return true;
    return false;
  };
  artifacts::NavMesh m;
  m.module = module;
  m.robot_radius_m = 0.2;
  auto vid = [&](int c, int r) { return std::int32_t(r * (cols + 1) + c); };
  for (int r = 0; r <= rows; ++r)
    for (int c = 0; c <= cols; ++c)
      m.vertices.push_back({origin.x + c * cell_m, origin.y + r * cell_m});
  std::mt19937 rng(diagonal_seed);
  for (int r = 0; r < rows; ++r)
    for (int c = 0; c < cols; ++c) {
      if (blocked(c, r)) continue;
      const auto a = vid(c, r), b = vid(c + 1, r), cc = vid(c + 1, r + 1), d = vid(c, r + 1);
      if (rng() & 1u) {
        m.triangles.push_back({a, b, cc});
        m.triangles.push_back({a, cc, d});
      } else {
        m.triangles.push_back({a, b, d});
        m.triangles.push_back({b, cc, d});
      }
    }
  // Unused vertices (inside pillars) are harmless; adjacency through an edge map.
  std::map<std::pair<std::int32_t, std::int32_t>, std::pair<int, int>> edge;
  m.adjacency.assign(m.triangles.size(), {-1, -1, -1});
  for (std::size_t t = 0; t < m.triangles.size(); ++t)
    for (int k = 0; k < 3; ++k) {
      const auto u = m.triangles[t][k], v = m.triangles[t][(k + 1) % 3];
      const auto it = edge.find({v, u});
      if (it != edge.end()) {
        m.adjacency[t][k] = it->second.first;
        m.adjacency[std::size_t(it->second.first)][it->second.second] = int(t);
      } else {
        edge[{u, v}] = {int(t), k};
      }
    }
  artifacts::PolygonWithHoles p;
  const double W = cols * cell_m, H = rows * cell_m;
  p.outer = {
      origin, {origin.x + W, origin.y}, {origin.x + W, origin.y + H}, {origin.x, origin.y + H}};
  for (const auto& h : holes) {
    const double x0 = origin.x + h.col0 * cell_m, x1 = origin.x + (h.col1 + 1) * cell_m;
    const double y0 = origin.y + h.row0 * cell_m, y1 = origin.y + (h.row1 + 1) * cell_m;
    p.holes.push_back({{x0, y0}, {x0, y1}, {x1, y1}, {x1, y0}});  // clockwise
  }
  m.free_space = {p};
  m.eroded = {p};
  return m;
}

inline double orient(core::Vec2 a, core::Vec2 b, core::Vec2 c) { return cross(b - a, c - a); }

inline bool on_ring_boundary(core::Vec2 p, const artifacts::Ring& ring, double eps) {
  for (std::size_t i = 0, j = ring.size() - 1; i < ring.size(); j = i++) {
    const core::Vec2 a = ring[j], ab = ring[i] - ring[j];
    const double l2 = dot(ab, ab);
    const double t = l2 > 0 ? std::clamp(dot(p - a, ab) / l2, 0.0, 1.0) : 0.0;
    if (norm(a + t * ab - p) <= eps) return true;
  }
  return false;
}

// Inside a ring by crossing number (points on the boundary: either answer).
inline bool in_ring(core::Vec2 p, const artifacts::Ring& ring) {
  bool in = false;
  for (std::size_t i = 0, j = ring.size() - 1; i < ring.size(); j = i++) {
    const core::Vec2 a = ring[j], b = ring[i];
    if ((a.y > p.y) != (b.y > p.y) && p.x < a.x + (p.y - a.y) * (b.x - a.x) / (b.y - a.y)) in = !in;
  }
  return in;
}

// In the closure of the free space: inside or on an outer ring, not strictly inside a hole.
inline bool in_free_space(core::Vec2 p, const std::vector<artifacts::PolygonWithHoles>& polys,
                          double eps = 1e-9) {
  for (const auto& poly : polys) {
    if (!in_ring(p, poly.outer) && !on_ring_boundary(p, poly.outer, eps)) continue;
    bool in_hole = false;
    for (const auto& h : poly.holes)
      if (in_ring(p, h) && !on_ring_boundary(p, h, eps)) in_hole = true;
    if (!in_hole) return true;
  }
  return false;
}

// Every ring edge of the polygons.
inline std::vector<std::pair<core::Vec2, core::Vec2>> polygon_edges(
    const std::vector<artifacts::PolygonWithHoles>& polys) {
  std::vector<std::pair<core::Vec2, core::Vec2>> e;
  auto add = [&](const artifacts::Ring& r) {
    for (std::size_t i = 0; i < r.size(); ++i) e.emplace_back(r[i], r[(i + 1) % r.size()]);
  };
  for (const auto& p : polys) {
    add(p.outer);
    for (const auto& h : p.holes) add(h);
  }
  return e;
}

// The segment ab lies in the closed free space: it crosses no edge properly, and between the
// polygon vertices it touches every piece's midpoint is in the free space.
inline bool segment_in_free_space(core::Vec2 a, core::Vec2 b,
                                  const std::vector<artifacts::PolygonWithHoles>& polys,
                                  const std::vector<std::pair<core::Vec2, core::Vec2>>& edges,
                                  double eps = 1e-9) {
  std::vector<double> ts{0.0, 1.0};
  const core::Vec2 ab = b - a;
  const double len = norm(ab);
  for (const auto& [p, q] : edges) {
    const double o1 = orient(a, b, p), o2 = orient(a, b, q), o3 = orient(p, q, a),
                 o4 = orient(p, q, b);
    const double s1 = eps * norm(q - p) * 10, s2 = eps * len * 10;
    if (((o1 > s2 && o2 < -s2) || (o1 < -s2 && o2 > s2)) &&
        ((o3 > s1 && o4 < -s1) || (o3 < -s1 && o4 > s1)))
      return false;
    if (len > 0)
      for (const core::Vec2 v : {p, q}) {
        const double t = dot(v - a, ab) / (len * len);
        if (t > 0 && t < 1 && norm(a + t * ab - v) <= 1e-7) ts.push_back(t);
      }
  }
  std::sort(ts.begin(), ts.end());
  for (std::size_t i = 0; i + 1 < ts.size(); ++i)
    if (ts[i + 1] - ts[i] > 1e-12 &&
        !in_free_space(a + (0.5 * (ts[i] + ts[i + 1])) * ab, polys, 1e-7))
      return false;
  return true;
}

// Length of the exact shortest path from s to t in the closed free space, +inf if none. The
// path bends only at polygon vertices, so the visibility graph over them (plus s and t) holds
// it; Dijkstra with visibility tested when an edge is relaxed. O(n^2 e): fixtures only.
inline double oracle_shortest_length(core::Vec2 s, core::Vec2 t,
                                     const std::vector<artifacts::PolygonWithHoles>& polys) {
  const auto edges = polygon_edges(polys);
  std::vector<core::Vec2> nodes{s, t};
  for (const auto& [p, q] : edges) nodes.push_back(p);
  std::vector<double> dist(nodes.size(), std::numeric_limits<double>::infinity());
  std::vector<std::uint8_t> done(nodes.size(), 0);
  dist[0] = 0.0;
  for (;;) {
    std::size_t u = nodes.size();
    for (std::size_t i = 0; i < nodes.size(); ++i)
      if (!done[i] && (u == nodes.size() || dist[i] < dist[u])) u = i;
    if (u == nodes.size() || !std::isfinite(dist[u]))
      return std::numeric_limits<double>::infinity();
    if (u == 1) return dist[1];
    done[u] = 1;
    for (std::size_t v = 0; v < nodes.size(); ++v) {
      if (done[v]) continue;
      const double d = dist[u] + norm(nodes[v] - nodes[u]);
      if (d < dist[v] && segment_in_free_space(nodes[u], nodes[v], polys, edges)) dist[v] = d;
    }
  }
}

}  // namespace floorcast::nav_testing

#include <cstdlib>
#include <filesystem>
#include <optional>
#include <string>

namespace floorcast::nav_testing {

// The campus artifacts: $FLOORCAST_FLOORS, else the build tree's floors/ (`make floors`);
// nullopt when module 00's navmesh is absent, so the caller can skip with a message.
inline std::optional<std::filesystem::path> campus_floors(const char* build_default) {
  std::filesystem::path dir = build_default;
  if (const char* env = std::getenv("FLOORCAST_FLOORS"); env && *env) dir = env;
  if (!std::filesystem::exists(dir / "00" / "navmesh.h5")) return std::nullopt;
  return dir;
}

}  // namespace floorcast::nav_testing

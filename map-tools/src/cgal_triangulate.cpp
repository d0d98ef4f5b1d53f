// CGAL translation unit 2 of 2: constrained Delaunay triangulation of a polygonal domain.
#include <CGAL/Constrained_Delaunay_triangulation_2.h>
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Triangulation_face_base_with_info_2.h>
#include <CGAL/Triangulation_vertex_base_with_info_2.h>

#include <list>

#include "cgal_ops.hpp"

namespace floorcast::maptools::cgal {
namespace {

struct FaceInfo {
  int nesting_level = -1;
  std::int32_t id = -1;
  bool in_domain() const { return nesting_level % 2 == 1; }
};

using K = CGAL::Exact_predicates_inexact_constructions_kernel;
using Vb = CGAL::Triangulation_vertex_base_with_info_2<std::int32_t, K>;
using Fbb = CGAL::Triangulation_face_base_with_info_2<FaceInfo, K>;
using Fb = CGAL::Constrained_triangulation_face_base_2<K, Fbb>;
using Tds = CGAL::Triangulation_data_structure_2<Vb, Fb>;
// Exact predicates; intersecting constraints (which the exact Boolean stage should never
// leave, but rounding to doubles might) get approximate intersection points.
using CDT = CGAL::Constrained_Delaunay_triangulation_2<K, Tds, CGAL::Exact_predicates_tag>;
using Face_handle = CDT::Face_handle;

void mark_from(CDT& cdt, Face_handle start, int level, std::list<CDT::Edge>& border) {
  if (start->info().nesting_level != -1) return;
  std::list<Face_handle> queue{start};
  while (!queue.empty()) {
    Face_handle f = queue.front();
    queue.pop_front();
    if (f->info().nesting_level != -1) continue;
    f->info().nesting_level = level;
    for (int i = 0; i < 3; ++i) {
      const CDT::Edge e(f, i);
      const Face_handle n = f->neighbor(i);
      if (n->info().nesting_level != -1) continue;
      if (cdt.is_constrained(e))
        border.push_back(e);
      else
        queue.push_back(n);
    }
  }
}

// Nesting depth of every face: 0 for the infinite face's region, +1 across each constraint.
void mark_domains(CDT& cdt) {
  std::list<CDT::Edge> border;
  mark_from(cdt, cdt.infinite_face(), 0, border);
  while (!border.empty()) {
    const CDT::Edge e = border.front();
    border.pop_front();
    const Face_handle n = e.first->neighbor(e.second);
    if (n->info().nesting_level == -1) mark_from(cdt, n, e.first->info().nesting_level + 1, border);
  }
}

void insert_ring(CDT& cdt, const artifacts::Ring& r) {
  std::vector<K::Point_2> pts;
  pts.reserve(r.size());
  for (const core::Vec2& v : r) pts.emplace_back(v.x, v.y);
  cdt.insert_constraint(pts.begin(), pts.end(), true);
}

}  // namespace

Triangulation triangulate(const std::vector<artifacts::PolygonWithHoles>& polygons) {
  CDT cdt;
  for (const artifacts::PolygonWithHoles& p : polygons) {
    insert_ring(cdt, p.outer);
    for (const artifacts::Ring& h : p.holes) insert_ring(cdt, h);
  }
  Triangulation out;
  // Nothing to triangulate (no rings, or only degenerate ones): CGAL's triangulation has no
  // faces to mark below dimension 2, and walking them would read past its infinite vertex.
  if (cdt.dimension() < 2) return out;
  mark_domains(cdt);
  for (auto v : cdt.finite_vertex_handles()) v->info() = -1;
  std::int32_t next = 0;
  for (Face_handle f : cdt.finite_face_handles()) {
    if (!f->info().in_domain()) continue;
    f->info().id = next++;
    std::array<std::int32_t, 3> tri{};
    for (int i = 0; i < 3; ++i) {
      auto v = f->vertex(i);
      if (v->info() < 0) {
        v->info() = std::int32_t(out.vertices.size());
        out.vertices.push_back({v->point().x(), v->point().y()});
      }
      tri[std::size_t(i)] = v->info();
    }
    out.triangles.push_back(tri);  // CGAL faces are counter-clockwise
  }
  out.adjacency.resize(out.triangles.size());
  for (Face_handle f : cdt.finite_face_handles()) {
    if (!f->info().in_domain()) continue;
    for (int i = 0; i < 3; ++i) {
      // Our edge i runs from vertex i to vertex i+1: CGAL's neighbour opposite vertex i+2.
      const Face_handle n = f->neighbor((i + 2) % 3);
      const bool inside = !cdt.is_infinite(n) && n->info().in_domain();
      out.adjacency[std::size_t(f->info().id)][std::size_t(i)] = inside ? n->info().id : -1;
    }
  }
  return out;
}

}  // namespace floorcast::maptools::cgal

#pragma once
// From CAD polylines to clean rings (the appendices' Polyfit step, and the repairs CAD exports
// need): arcs given by bulges are sampled, densely sampled curves simplified, duplicate vertices
// dropped, a last vertex repeating the first merged, orientation normalised; what cannot be
// repaired (fewer than 3 distinct points, zero area, a self-intersection) is refused naming the
// polyline and the coordinates.
#include <optional>
#include <string>
#include <vector>

#include "floorcast/artifacts/navmesh.hpp"
#include "floorcast/maptools/polyline_csv.hpp"

namespace floorcast::maptools {

struct FitOptions {
  double spacing_m = 0.1;     // largest node spacing on a fitted arc
  double tolerance_m = 0.01;  // largest deviation of the polygon from the curve
  // A last vertex within this distance of the first closes the ring (and is dropped);
  // consecutive vertices closer than 1e-6 m are duplicates.
  double close_tolerance_m = 0.01;
  void validate() const;
};

struct NamedRing {
  std::string id;
  int line = 0;          // first source line
  artifacts::Ring ring;  // counter-clockwise
};

double signed_area(const artifacts::Ring& r);  // > 0 for counter-clockwise

// The points strictly between p0 and p1 on the arc of the given bulge (DXF: bulge = tan(theta/4),
// theta the included angle, > 0 counter-clockwise), with chords no longer than spacing and no
// farther than tolerance from the arc. Empty for bulge 0.
std::vector<core::Vec2> arc_points(core::Vec2 p0, core::Vec2 p1, double bulge, double spacing_m,
                                   double tolerance_m);

// Douglas-Peucker (1973) on an open chain: keeps the end points and every point needed to stay
// within tolerance of the original chain.
std::vector<core::Vec2> simplify_chain(const std::vector<core::Vec2>& chain, double tolerance_m);

struct SelfIntersection {
  std::size_t edge_a, edge_b;  // edge i runs from vertex i to vertex i+1 (mod n)
  core::Vec2 point;
};
// The first pair of non-adjacent edges that touch or cross (least edge_a, then edge_b), by a
// sort-and-sweep over the edges' x extents.
std::optional<SelfIntersection> find_self_intersection(const artifacts::Ring& r);

// Fits and repairs one polyline into a counter-clockwise ring. Throws naming `source` and the
// polyline's id and line.
NamedRing fit_ring(const Polyline& pl, const FitOptions& opt, const std::string& source);

}  // namespace floorcast::maptools

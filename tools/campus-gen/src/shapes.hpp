#pragma once
// Geometry of the generated campus: wall rectangles, whose union is traced exactly into
// rectilinear rings, and free-standing curved obstacles as rings whose edges carry a DXF bulge.
#include <cstdint>
#include <string>
#include <vector>

#include "floorcast/core/geometry.hpp"

namespace floorcast::campus {

// An axis-aligned solid (a piece of wall, a pillar, a shelf), metres.
struct Rect {
  double x0 = 0, y0 = 0, x1 = 0, y1 = 0;
};

// A vertex of a polyline and the bulge of the edge to the next vertex: DXF convention,
// bulge = tan(theta / 4) with theta the arc's included angle, positive counter-clockwise; 0 is a
// straight edge.
struct Vertex {
  core::Vec2 p;
  double bulge = 0.0;
};

// A closed ring (the edge from the last vertex back to the first is implied).
using BulgeRing = std::vector<Vertex>;
using Polyline = std::vector<core::Vec2>;

// The points of the arc from a to b with the given bulge, excluding a and including b, spaced
// at most max_step apart along the arc (a straight edge gives just b).
std::vector<core::Vec2> arc_points(core::Vec2 a, core::Vec2 b, double bulge, double max_step);

// The ring as a closed polyline (first point repeated at the end), arcs sampled at max_step.
Polyline flatten(const BulgeRing& ring, double max_step);

// Signed area of a closed polyline (first point may or may not be repeated); > 0 when
// counter-clockwise.
double signed_area(const Polyline& ring);

// A circle as four quarter arcs, counter-clockwise.
BulgeRing circle(core::Vec2 centre, double radius);
// A curved wall: the band between radii r_in and r_out from angle a0 to a1 (radians,
// counter-clockwise, a1 > a0), split into arcs of at most 180 degrees.
BulgeRing arc_band(core::Vec2 centre, double r_in, double r_out, double a0, double a1);

// The union of axis-aligned rectangles, traced exactly on the lattice of their coordinates.
// `inside` is the outline (cells outside it count as neither wall nor free).
class RectilinearPlan {
 public:
  RectilinearPlan(Rect outline, const std::vector<Rect>& walls);

  // Boundaries of the free region (inside the outline, outside every wall): rings with the free
  // side on the left, so outer boundaries run counter-clockwise and holes clockwise. Throws when
  // two boundaries touch at a point (the ring would be ambiguous).
  std::vector<Polyline> free_rings() const;
  // Boundaries of the walls' union: what a CAD print draws as double outlines.
  std::vector<Polyline> wall_rings() const;
  // Connected components of the free region (4-connected through shared edges).
  int free_components() const;
  // Whether p lies in free space at least `margin` away from every wall and the outline.
  bool is_free(core::Vec2 p, double margin = 0.0) const;

 private:
  std::vector<Polyline> trace(const std::vector<std::uint8_t>& mask, bool strict) const;
  Rect outline_;
  std::vector<Rect> walls_;
  std::vector<double> xs_, ys_;
  std::vector<std::uint8_t> free_, wall_;  // per lattice cell, row-major over (ys, xs)
};

}  // namespace floorcast::campus

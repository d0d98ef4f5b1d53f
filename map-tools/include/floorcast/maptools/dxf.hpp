#pragma once
// DXF drawings (AutoCAD's Drawing Exchange Format, ASCII) -> floorcast's own geometry: every
// curve on the chosen layers as a polyline in metres, blocks expanded, then the closed outlines
// the grid and the navmesh are built from. The file is read with dxflib (QCAD's reader, Debian
// libdxflib-dev); why that library and what it covers: docs/map-preparation.md#dxf-drawings.
//
// Entities: LINE, LWPOLYLINE and POLYLINE (bulges), ARC, CIRCLE, ELLIPSE (and elliptic arcs),
// SPLINE (control points and knots, or fit points), INSERT of blocks (nested, scaled, rotated,
// mirrored; entities on layer 0 inside a block take the INSERT's layer), entities drawn with an
// extrusion of (0, 0, -1) (mirrored arcs). Layers that are off or frozen are skipped. Units from
// $INSUNITS (in, ft, mm, cm, dm, m) unless given. Other entities (TEXT, HATCH, DIMENSION, ...)
// are counted per layer and not drawn.
#include <filesystem>
#include <map>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "floorcast/core/geometry.hpp"
#include "floorcast/maptools/polyline_csv.hpp"

namespace floorcast::maptools {

// One curve of the drawing, flattened: chords within the tolerance of the true curve.
struct DxfPath {
  std::string layer;
  std::string entity;  // "LINE", "LWPOLYLINE", ..., with " in block NAME" when inserted
  int line = 0;        // line of the entity's first group in the file (1-based)
  bool closed = false;
  std::vector<core::Vec2> points;  // metres; a closed path does not repeat its first point
};

struct DxfLayer {
  std::string name;
  bool off = false, frozen = false;
  std::map<std::string, std::size_t> entities;  // entity type -> count (blocks expanded)
  std::size_t paths = 0;                        // curves drawn (the types above that are curves)
  core::Vec2 min{1e300, 1e300}, max{-1e300, -1e300};  // extent of its curves, metres
  bool has_extent() const { return min.x <= max.x; }
  std::size_t entity_count() const;
};

struct DxfReadOptions {
  // Layers whose curves are kept (empty: every layer that is on). Naming a layer the drawing
  // does not have, or one that is off or frozen, is an error.
  std::vector<std::string> layers;
  std::optional<double> unit_m;  // metres per drawing unit; overrides $INSUNITS
  double tolerance_m = 0.005;    // largest distance of a chord from its arc, ellipse or spline
};

struct DxfDrawing {
  std::string source;
  double unit_m = 1;
  std::string units;  // how unit_m was decided: "$INSUNITS 4 (mm)", "--units cm"
  std::map<std::string, DxfLayer> layers;
  std::vector<DxfPath> paths;  // on the chosen layers, in file order
  std::size_t entities = 0;    // every entity read (blocks expanded), on every layer
};

// Reads `path`. Throws floorcast::core::Error naming the file, and the entity, layer and line
// where there is one: binary DXF, a file without its EOF (truncated), no or unknown units without
// `unit_m`, a layer that is not in the drawing or off, more than bounds::kMaxDxfEntities entities
// or bounds::kMaxDenseVertices vertices, a coordinate outside core::limits::kCoordinate, a block
// inserted in itself or nested deeper than bounds::kMaxDxfBlockDepth.
DxfDrawing read_dxf(const std::filesystem::path& path, const DxfReadOptions& options);
// The same on the drawing's text (`name` stands for the file in messages).
DxfDrawing parse_dxf(std::string_view text, const std::string& name, const DxfReadOptions& options);

// Metres per drawing unit for the DXF unit names --units takes: mm, cm, dm, m, in, ft.
double dxf_unit_m(const std::string& name, const std::string& what);

// The drawing's curves as closed outlines (polylines of floorcast's polyline CSV model, so the
// navmesh builder takes them as it takes a CSV): closed paths as they are, open ones (walls drawn
// as LINE and ARC pieces) chained end to end where their ends meet within `join_m`. A chain that
// does not close is refused, naming its first entity, layer and line and where it stays open.
std::vector<Polyline> dxf_outlines(const DxfDrawing& drawing,
                                   const std::vector<std::string>& layers, double join_m = 1e-3);

}  // namespace floorcast::maptools

// The module as an architect's DXF drawing (dxf_export.hpp). Written as group-code text by hand
// (AutoCAD DXF Reference: a group is a code line and a value line), R2000-style sections
// HEADER, TABLES (LAYER), BLOCKS, ENTITIES.
#include "dxf_export.hpp"

#include <cmath>
#include <cstdio>
#include <numbers>

#include "floorcast/core/error.hpp"

namespace floorcast::campus {
namespace {

constexpr double kPi = std::numbers::pi;

class Dxf {
 public:
  explicit Dxf(double k) : k_(k) {}
  void g(int code, const std::string& v) {
    out_ += std::to_string(code);
    out_ += '\n';
    out_ += v;
    out_ += '\n';
  }
  void g(int code, int v) { g(code, std::to_string(v)); }
  void num(int code, double v) {  // a length in drawing units
    g(code, fmt(v * k_));
  }
  void raw(int code, double v) { g(code, fmt(v)); }  // angles, bulges, ratios
  void xy(int code, core::Vec2 p) {
    num(code, p.x);
    num(code + 10, p.y);
  }
  static std::string fmt(double v) {
    char b[64];
    std::snprintf(b, sizeof b, "%.6f", v);
    std::string s = b;
    while (s.back() == '0') s.pop_back();
    if (s.back() == '.') s.pop_back();
    if (s == "-0") s = "0";
    return s;
  }
  std::string& text() { return out_; }

  void lwpolyline(const std::string& layer, const BulgeRing& r, bool closed = true) {
    g(0, "LWPOLYLINE");
    g(8, layer);
    g(90, int(r.size()));
    g(70, closed ? 1 : 0);
    for (const Vertex& v : r) {
      xy(10, v.p);
      if (v.bulge != 0) raw(42, v.bulge);
    }
  }
  void line(const std::string& layer, core::Vec2 a, core::Vec2 b) {
    g(0, "LINE");
    g(8, layer);
    xy(10, a);
    xy(11, b);
  }
  void arc(const std::string& layer, core::Vec2 c, double r, double a0_deg, double a1_deg) {
    g(0, "ARC");
    g(8, layer);
    xy(10, c);
    num(40, r);
    raw(50, a0_deg);
    raw(51, a1_deg);
  }
  void circle(const std::string& layer, core::Vec2 c, double r) {
    g(0, "CIRCLE");
    g(8, layer);
    xy(10, c);
    num(40, r);
  }
  void insert(const std::string& layer, const std::string& block, core::Vec2 at, double sx,
              double sy, double angle_deg) {
    g(0, "INSERT");
    g(8, layer);
    g(2, block);
    xy(10, at);
    raw(41, sx);
    raw(42, sy);
    raw(50, angle_deg);
  }

 private:
  double k_;
  std::string out_;
};

int insunits_of(const std::string& u) { return u == "mm" ? 4 : u == "cm" ? 5 : 6; }
double units_per_m(const std::string& u) { return u == "mm" ? 1000 : u == "cm" ? 100 : 1; }

// A ring of four equal quarter arcs around a centre: what shapes.hpp's circle() gives.
bool is_circle(const BulgeRing& r, core::Vec2& c, double& radius) {
  if (r.size() != 4) return false;
  for (const Vertex& v : r)
    if (std::abs(v.bulge - std::tan(kPi / 8)) > 1e-12) return false;
  c = 0.5 * (r[0].p + r[2].p);
  radius = norm(r[0].p - c);
  for (const Vertex& v : r)
    if (std::abs(norm(v.p - c) - radius) > 1e-9) return false;
  return true;
}

// The ring as LINE and ARC pieces meeting end to end (walls as CAD often has them).
void pieces(Dxf& d, const std::string& layer, const BulgeRing& r) {
  for (std::size_t i = 0; i < r.size(); ++i) {
    const core::Vec2 p = r[i].p, q = r[(i + 1) % r.size()].p;
    const double b = r[i].bulge;
    if (b == 0) {
      d.line(layer, p, q);
      continue;
    }
    const core::Vec2 dv = q - p;
    const double chord = norm(dv);
    const core::Vec2 left{-dv.y / chord, dv.x / chord};
    const double h = chord / 2 * (1 - b * b) / (2 * b);
    const core::Vec2 c = 0.5 * (p + q) + h * left;
    const double rad = std::hypot(chord / 2, h);
    double a0 = std::atan2(p.y - c.y, p.x - c.x) * 180 / kPi;
    double a1 = std::atan2(q.y - c.y, q.x - c.x) * 180 / kPi;
    if (b < 0) std::swap(a0, a1);  // ARC runs counter-clockwise from 50 to 51
    d.arc(layer, c, rad, a0, a1);
  }
}

}  // namespace

std::string module_dxf(const ModuleDesign& m, const RectilinearPlan& plan) {
  const double k = units_per_m(m.csv_units);  // drawing units per metre
  Dxf d(k);
  d.g(999, "campus-gen module " + std::to_string(m.id) + " (" + m.name +
               "): an architect's drawing, docs/map-preparation.md#dxf-drawings");
  d.g(0, "SECTION");
  d.g(2, "HEADER");
  d.g(9, "$ACADVER");
  d.g(1, "AC1015");
  d.g(9, "$INSUNITS");
  d.g(70, insunits_of(m.csv_units));
  d.g(0, "ENDSEC");

  struct Layer {
    const char* name;
    int colour;  // negative: off
    int flags;
  };
  const Layer layers[] = {{"0", 7, 0},           {kWallLayer, 7, 0},     {kOutlineLayer, 8, 0},
                          {kZoneLayer, 3, 0},    {kDoorLayer, 4, 0},     {kFurnitureLayer, 6, 0},
                          {"A-ANNO-TEXT", 2, 0}, {"A-WALL-DEMO", -1, 0}, {"A-GRID", 9, 1}};
  d.g(0, "SECTION");
  d.g(2, "TABLES");
  d.g(0, "TABLE");
  d.g(2, "LAYER");
  d.g(70, int(std::size(layers)));
  for (const Layer& l : layers) {
    d.g(0, "LAYER");
    d.g(2, l.name);
    d.g(70, l.flags);
    d.g(62, l.colour);
    d.g(6, "CONTINUOUS");
  }
  d.g(0, "ENDTAB");
  d.g(0, "ENDSEC");

  // Blocks: a unit wall piece (on layer 0, so it takes the INSERT's layer), and the same piece
  // inserted once more inside another block (nesting).
  d.g(0, "SECTION");
  d.g(2, "BLOCKS");
  d.g(0, "BLOCK");
  d.g(8, "0");
  d.g(2, "WALL-PIECE");
  d.g(70, 0);
  d.xy(10, {0, 0});
  const double one = 1 / k;  // one drawing unit, in metres
  d.lwpolyline("0", {{{0, 0}, 0}, {{one, 0}, 0}, {{one, one}, 0}, {{0, one}, 0}});
  d.g(0, "ENDBLK");
  d.g(8, "0");
  d.g(0, "BLOCK");
  d.g(8, "0");
  d.g(2, "WALL-NESTED");
  d.g(70, 0);
  d.xy(10, {0, 0});
  d.insert("0", "WALL-PIECE", {0, 0}, 1, 1, 0);
  d.g(0, "ENDBLK");
  d.g(8, "0");
  d.g(0, "ENDSEC");

  d.g(0, "SECTION");
  d.g(2, "ENTITIES");
  // The outline, on its own layer (the building's outer face: what boundary.csv holds).
  d.lwpolyline(kOutlineLayer, {{to_map({0, 0}), 0},
                               {to_map({m.width_m, 0}), 0},
                               {to_map({m.width_m, m.height_m}), 0},
                               {to_map({0, m.height_m}), 0}});
  // Walls: most as closed polylines, some as four LINEs, some as blocks inserted scaled,
  // rotated, mirrored, or through a nested block; the geometry is the same rectangle each time.
  // Block coordinates are in drawing units: the unit piece is one drawing unit wide, so the
  // scale is the size in drawing units.
  for (std::size_t i = 0; i < m.walls.size(); ++i) {
    const Rect& r = m.walls[i];
    const core::Vec2 a = to_map({r.x0, r.y0}), b = to_map({r.x1, r.y0}), c = to_map({r.x1, r.y1}),
                     e = to_map({r.x0, r.y1});
    const double w = (r.x1 - r.x0) * k, h = (r.y1 - r.y0) * k;
    switch ((i + std::size_t(m.id)) % 7) {
      case 1:
        d.line(kWallLayer, a, b), d.line(kWallLayer, c, b), d.line(kWallLayer, c, e),
            d.line(kWallLayer, a, e);
        break;
      case 2:
        d.insert(kWallLayer, "WALL-PIECE", a, w, h, 0);
        break;
      case 3:
        d.insert(kWallLayer, "WALL-PIECE", b, h, w, 90);
        break;  // rotated
      case 4:
        d.insert(kWallLayer, "WALL-PIECE", b, -w, h, 0);
        break;  // mirrored
      case 5:
        d.insert(kWallLayer, "WALL-NESTED", a, w, h, 0);
        break;  // nested
      default:
        d.lwpolyline(kWallLayer, {{a, 0}, {b, 0}, {c, 0}, {e, 0}});
        break;
    }
  }
  // Curved obstacles: circles as CIRCLE, the rest as bulged polylines or LINE and ARC pieces.
  for (std::size_t i = 0; i < m.curved.size(); ++i) {
    BulgeRing r = m.curved[i];
    for (Vertex& v : r) v.p = to_map(v.p);
    core::Vec2 centre;
    double radius = 0;
    if (is_circle(r, centre, radius))
      d.circle(kWallLayer, centre, radius);
    else if (i % 2 == 1)
      pieces(d, kWallLayer, r);
    else
      d.lwpolyline(kWallLayer, r);
  }
  // Rooms: the free region's outer boundaries as a zone layer (facility management's areas;
  // free = their union minus the walls).
  for (const Polyline& ring : plan.free_rings()) {
    Polyline p = ring;
    if (p.size() > 1 && p.front() == p.back()) p.pop_back();
    if (signed_area(p) <= 0) continue;  // holes (pillars, wall islands) run clockwise
    BulgeRing z;
    for (core::Vec2 v : p) z.push_back({to_map(v), 0});
    d.lwpolyline(kZoneLayer, z);
  }
  // Door symbols, furniture, text: what an architect's drawing also holds, on their own layers.
  for (std::size_t i = 0; i < m.seeds.size(); ++i) {
    const core::Vec2 s = to_map(m.seeds[i]);
    d.line(kDoorLayer, s, s + core::Vec2{0, 0.8});
    d.arc(kDoorLayer, s, 0.8, 0, 90);
    d.lwpolyline(kFurnitureLayer, {{s + core::Vec2{1.0, -0.3}, 0},
                                   {s + core::Vec2{2.2, -0.3}, 0},
                                   {s + core::Vec2{2.2, 0.3}, 0},
                                   {s + core::Vec2{1.0, 0.3}, 0}});
    d.circle(kFurnitureLayer, s + core::Vec2{-1.2, 0}, 0.45);
    d.g(0, "ELLIPSE");
    d.g(8, kFurnitureLayer);
    d.xy(10, s + core::Vec2{0, -1.2});
    d.xy(11, {0.6, 0});
    d.raw(40, 0.5);
    d.raw(41, 0);
    d.raw(42, 2 * kPi);
    d.g(0, "TEXT");
    d.g(8, "A-ANNO-TEXT");
    d.xy(10, s + core::Vec2{0, 1.2});
    d.num(40, 0.25);
    d.g(1, m.name);
  }
  // A demolished wall on a layer that is off: a reader that ignores layer states would close
  // the corridor with it.
  d.lwpolyline(
      "A-WALL-DEMO",
      {{to_map({0, 0}), 0}, {to_map({m.width_m, m.height_m}), 0}, {to_map({0, m.height_m}), 0}});
  d.line("A-GRID", to_map({0, 0}), to_map({m.width_m, 0}));
  d.g(0, "ENDSEC");
  d.g(0, "EOF");
  return std::move(d.text());
}

}  // namespace floorcast::campus

// DXF reading through dxflib (docs/map-preparation.md#dxf-drawings): dxflib parses the group
// codes and hands over one entity at a time; this file keeps them as primitives (per block, and
// the model space), expands the INSERTs with their affine transforms, and flattens every curve
// into chords within the tolerance in world coordinates.
#include <dxflib/dl_creationadapter.h>
#include <dxflib/dl_dxf.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <numbers>
#include <set>
#include <sstream>
#include <variant>

#include "floorcast/core/error.hpp"
#include "floorcast/core/limits.hpp"
#include "floorcast/maptools/bounds.hpp"
#include "floorcast/maptools/dxf.hpp"

namespace floorcast::maptools {
namespace {

using core::Vec2;
constexpr double kPi = std::numbers::pi;

// x' = a x + b y + tx, y' = c x + d y + ty.
struct Affine {
  double a = 1, b = 0, c = 0, d = 1, tx = 0, ty = 0;
  Vec2 operator()(Vec2 p) const { return {a * p.x + b * p.y + tx, c * p.x + d * p.y + ty}; }
  Affine then(const Affine& o) const {  // o after this
    return {o.a * a + o.b * c, o.a * b + o.b * d,          o.c * a + o.d * c,
            o.c * b + o.d * d, o.a * tx + o.b * ty + o.tx, o.c * tx + o.d * ty + o.ty};
  }
  // The largest stretch of a vector (the matrix's largest singular value): chords within e of
  // a curve in block coordinates are within e * stretch of it once transformed.
  double stretch() const {
    const double s = a * a + b * b + c * c + d * d, det = a * d - b * c;
    return std::sqrt((s + std::sqrt(std::max(0.0, s * s - 4 * det * det))) / 2);
  }
};
Affine translate(Vec2 t) { return {1, 0, 0, 1, t.x, t.y}; }
// Rotation by an angle in degrees; quarter turns exactly (cos 90 deg is 6e-17 in floating point,
// which would tilt a rotated wall by that much and give the exact polygon stage slivers).
Affine rotate_deg(double deg) {
  const double q = deg / 90;
  if (q == std::round(q)) {
    static constexpr double kCos[4] = {1, 0, -1, 0}, kSin[4] = {0, 1, 0, -1};
    const int k = int((std::llround(q) % 4 + 4) % 4);
    return {kCos[k], -kSin[k], kSin[k], kCos[k], 0, 0};
  }
  const double rad = deg * std::numbers::pi / 180;
  return {std::cos(rad), -std::sin(rad), std::sin(rad), std::cos(rad), 0, 0};
}
Affine scale(double sx, double sy) { return {sx, 0, 0, sy, 0, 0}; }
// Object coordinates of an entity extruded along (0, 0, -1) to world coordinates: the DXF
// "arbitrary axis algorithm" (AutoCAD DXF Reference, "Object Coordinate Systems") gives the
// OCS x axis as world -x and the y axis as world y, i.e. a mirror in x. CAD writes mirrored
// arcs, circles and polylines this way.
const Affine kMirrorX{-1, 0, 0, 1, 0, 0};

struct Line {
  Vec2 a, b;
};
struct Poly {
  std::vector<Vec2> pts;
  std::vector<double> bulges;
  bool closed = false;
};
struct Arc {  // a full circle when sweep is 2 pi
  Vec2 c;
  double r, start, sweep;
};
struct Ellipse {
  Vec2 c, major;
  double ratio, t0, t1;
};
struct Spline {
  int degree = 3;
  std::vector<double> knots;
  std::vector<Vec2> ctrl;
  std::vector<double> weights;
  std::vector<Vec2> fit;
  bool closed = false;
};
struct Insert {
  std::string block;
  Affine t;  // block coordinates (base point at the origin) -> the containing space
  int cols = 1, rows = 1;
  Vec2 col_step, row_step;  // array offsets in the containing space
};
using Shape = std::variant<Line, Poly, Arc, Ellipse, Spline, Insert>;

struct Entity {
  std::string type, layer;
  int line = 0;
  Shape shape;
};

struct Block {
  Vec2 base;
  std::vector<Entity> entities;
  std::map<std::string, std::size_t> others;  // layer -> not-drawn entities ("TEXT" etc.) by type
  std::vector<std::pair<std::string, std::string>> other_list;  // (type, layer) in order
};

// Points of an arc, excluding the start, including the end: chords at most tol from the arc.
void arc_chain(std::vector<Vec2>& out, Vec2 c, double r, double start, double sweep, double tol) {
  const double step = r > tol ? 2 * std::acos(1 - tol / r) : kPi / 2;
  const int n = std::max(1, int(std::ceil(std::abs(sweep) / std::min(step, kPi / 4))));
  for (int k = 1; k <= n; ++k) {
    const double t = start + sweep * k / n;
    out.push_back({c.x + r * std::cos(t), c.y + r * std::sin(t)});
  }
}

// The arc of a bulge (tan of a quarter of the included angle, > 0 counter-clockwise) from p to
// q, excluding p, including q.
void bulge_chain(std::vector<Vec2>& out, Vec2 p, Vec2 q, double bulge, double tol) {
  const Vec2 d = q - p;
  const double chord = norm(d);
  if (bulge == 0 || chord == 0) {
    out.push_back(q);
    return;
  }
  const Vec2 left{-d.y / chord, d.x / chord};
  const double h = chord / 2 * (1 - bulge * bulge) / (2 * bulge);  // midpoint -> centre
  const Vec2 c = 0.5 * (p + q) + h * left;
  const double r = std::hypot(chord / 2, h);
  const double start = std::atan2(p.y - c.y, p.x - c.x);
  arc_chain(out, c, r, start, 4 * std::atan(bulge), tol);
  out.back() = q;
}

// NURBS point by de Boor's algorithm on homogeneous coordinates (Piegl & Tiller, The NURBS
// Book, 1997, algorithm A4.1).
Vec2 nurbs_point(const Spline& s, double u) {
  const int p = s.degree, n = int(s.ctrl.size()) - 1;
  int k = p;
  while (k < n && s.knots[std::size_t(k + 1)] <= u) ++k;
  std::vector<double> X(std::size_t(p + 1)), Y(std::size_t(p + 1)), W(std::size_t(p + 1));
  for (int j = 0; j <= p; ++j) {
    const std::size_t i = std::size_t(j + k - p);
    const double w = s.weights.empty() ? 1.0 : s.weights[i];
    X[std::size_t(j)] = s.ctrl[i].x * w, Y[std::size_t(j)] = s.ctrl[i].y * w, W[std::size_t(j)] = w;
  }
  for (int r = 1; r <= p; ++r)
    for (int j = p; j >= r; --j) {
      const double k0 = s.knots[std::size_t(j + k - p)], k1 = s.knots[std::size_t(j + 1 + k - r)];
      const double a = k1 > k0 ? (u - k0) / (k1 - k0) : 0.0;
      const std::size_t J = std::size_t(j);
      X[J] = (1 - a) * X[J - 1] + a * X[J];
      Y[J] = (1 - a) * Y[J - 1] + a * Y[J];
      W[J] = (1 - a) * W[J - 1] + a * W[J];
    }
  const double w = W[std::size_t(p)];
  return {X[std::size_t(p)] / w, Y[std::size_t(p)] / w};
}

double segment_distance(Vec2 p, Vec2 a, Vec2 b) {
  const Vec2 d = b - a;
  const double l2 = dot(d, d);
  const double t = l2 > 0 ? std::clamp(dot(p - a, d) / l2, 0.0, 1.0) : 0.0;
  return norm(p - (a + t * d));
}

// Bisects [u0, u1] until the curve's midpoint is within tol of the chord (depth-limited).
template <class F>
void refine(std::vector<Vec2>& out, const F& f, double u0, Vec2 p0, double u1, Vec2 p1, double tol,
            int depth) {
  const double um = (u0 + u1) / 2;
  const Vec2 pm = f(um);
  if (depth > 0 && segment_distance(pm, p0, p1) > tol) {
    refine(out, f, u0, p0, um, pm, tol, depth - 1);
    refine(out, f, um, pm, u1, p1, tol, depth - 1);
  } else {
    out.push_back(p1);
  }
}

class Reader : public DL_CreationAdapter {
 public:
  Reader(std::string name) : name_(std::move(name)) {}

  std::string name_;
  long pairs_ = 0, zero_pair_ = 0, entity_pair_ = 0;
  bool eof_ = false;
  std::string current_type_;  // the entity type whose groups are being read
  int insunits_ = -1;
  std::map<std::string, DxfLayer> layers;
  std::map<std::string, Block> blocks;
  Block model;
  Block* target_ = &model;
  std::string block_name_;
  std::size_t raw_entities_ = 0;
  // The polyline being read (LWPOLYLINE: all vertices at once; POLYLINE: one VERTEX each).
  std::optional<Entity> poly_;

  int line() const { return int(2 * entity_pair_ - 1); }

  void processCodeValuePair(unsigned int code, const std::string& value) override {
    ++pairs_;
    if (code == 0) {
      entity_pair_ = zero_pair_;
      zero_pair_ = pairs_;
      if (value == "EOF") eof_ = true;
      previous_type_ = current_type_;
      current_type_ = value;
    }
  }

  std::set<std::string> used_;  // layers entities are on (a drawing may have no LAYER table)
  void count(const std::string& type) { count(type, layer()); }
  void count(const std::string& type, const std::string& on) {
    used_.insert(on);
    if (++raw_entities_ > bounds::kMaxDxfEntities)
      core::fail(name_, ": more than ", bounds::kMaxDxfEntities, " entities (", type, " at line ",
                 line(), " on layer ", layer(),
                 " is one too many): a floor plan holds 10^4 to 10^5; split the drawing or "
                 "purge what it does not need (docs/reliability.md)");
  }
  std::string layer() { return attributes.getLayer().empty() ? "0" : attributes.getLayer(); }
  bool mirrored() {
    const double* n = getExtrusion()->getDirection();
    if (std::abs(n[0]) > 1e-9 || std::abs(n[1]) > 1e-9)
      core::fail(name_, ": ", previous_type_, " at line ", line(), " on layer ", layer(),
                 " is drawn out of the plan's plane (extrusion ", n[0], ", ", n[1], ", ", n[2],
                 "): only drawings in the XY plane are read");
    return n[2] < 0;
  }
  void add(const std::string& type, Shape s) {
    count(type);
    target_->entities.push_back({type, layer(), line(), std::move(s)});
  }
  void other(const std::string& type) {
    count(type);
    target_->other_list.emplace_back(type, layer());
  }
  std::string previous_type_;

  void addLayer(const DL_LayerData& d) override {
    DxfLayer& l = layers[d.name];
    l.name = d.name;
    l.frozen = (d.flags & 1) != 0;
    l.off = d.off || attributes.getColor() < 0;
  }
  void addBlock(const DL_BlockData& d) override {
    block_name_ = d.name;
    Block& b = blocks[d.name];
    b = Block{};
    b.base = {d.bpx, d.bpy};
    target_ = &b;
  }
  void endBlock() override {
    flush_poly();
    target_ = &model;
  }
  void setVariableInt(const std::string& key, int value, int) override {
    if (key == "$INSUNITS") insunits_ = value;
  }

  void addLine(const DL_LineData& d) override { add("LINE", Line{{d.x1, d.y1}, {d.x2, d.y2}}); }
  void addArc(const DL_ArcData& d) override {
    double sweep = std::fmod(d.angle2 - d.angle1, 360.0);
    if (sweep <= 1e-9) sweep += 360.0;  // counter-clockwise from angle1 to angle2
    Arc a{{d.cx, d.cy}, d.radius, d.angle1 * kPi / 180, sweep * kPi / 180};
    positive_radius("ARC", d.radius);
    if (mirrored()) a = mirror(a);
    add("ARC", a);
  }
  void addCircle(const DL_CircleData& d) override {
    positive_radius("CIRCLE", d.radius);
    Arc a{{d.cx, d.cy}, d.radius, 0, 2 * kPi};
    if (mirrored()) a = mirror(a);
    add("CIRCLE", a);
  }
  void addEllipse(const DL_EllipseData& d) override {
    if (!(d.ratio > 0 && d.ratio <= 1) || std::hypot(d.mx, d.my) == 0)
      core::fail(name_, ": ELLIPSE at line ", line(), " on layer ", layer(), " has axis ratio ",
                 d.ratio, " and major axis (", d.mx, ", ", d.my,
                 "): expected a ratio in (0, 1] and a non-zero axis");
    double t1 = d.angle2;
    while (t1 <= d.angle1) t1 += 2 * kPi;
    if (t1 - d.angle1 >= 2 * kPi - 1e-6) t1 = d.angle1 + 2 * kPi;
    Ellipse e{{d.cx, d.cy}, {d.mx, d.my}, d.ratio, d.angle1, std::min(t1, d.angle1 + 2 * kPi)};
    // ELLIPSE points are in world coordinates; an extrusion of -z runs the parameter clockwise.
    if (mirrored()) e.ratio = -e.ratio;
    add("ELLIPSE", e);
  }
  void addPolyline(const DL_PolylineData& d) override {
    flush_poly();
    // dxflib reports an entity when the group after it arrives: a POLYLINE at its first VERTEX
    // (its vertices follow, up to SEQEND), an LWPOLYLINE with all its vertices at once.
    const std::string type = previous_type_ == "LWPOLYLINE" ? "LWPOLYLINE" : "POLYLINE";
    if (type == "POLYLINE" && (d.flags & (16 | 64)) != 0) {  // polygon and polyface meshes
      other("POLYLINE (mesh)");
      return;
    }
    Poly p;
    p.closed = (d.flags & 1) != 0;
    poly_ = Entity{type, layer(), line(), p};
    poly_mirrored_ = mirrored();
  }
  void addVertex(const DL_VertexData& d) override {
    if (!poly_) return;
    auto& p = std::get<Poly>(poly_->shape);
    if (!std::isfinite(d.bulge) || !bounds::kBulge.contains(d.bulge))
      core::fail(name_, ": ", poly_->type, " at line ", poly_->line, " on layer ", poly_->layer,
                 ": vertex ", p.pts.size() + 1, " has bulge ", d.bulge,
                 ", outside [-100, 100] (an arc of at most 357.7 degrees)");
    p.pts.push_back({d.x, d.y});
    p.bulges.push_back(d.bulge);
  }
  void endSequence() override { flush_poly(); }
  void endEntity() override {
    if (poly_ && poly_->type == "LWPOLYLINE") flush_poly();
  }
  void flush_poly() {
    if (!poly_) return;
    Entity e = std::move(*poly_);
    poly_.reset();
    auto& p = std::get<Poly>(e.shape);
    if (poly_mirrored_) {
      for (Vec2& v : p.pts) v.x = -v.x;
      for (double& b : p.bulges) b = -b;
    }
    count(e.type, e.layer);
    target_->entities.push_back(std::move(e));
  }
  bool poly_mirrored_ = false;

  void addSpline(const DL_SplineData& d) override {
    if (d.degree < 1 || d.degree > 10)
      core::fail(name_, ": SPLINE at line ", line(), " on layer ", layer(), " has degree ",
                 d.degree, ": expected 1 to 10");
    Spline s;
    s.degree = int(d.degree);
    s.closed = (d.flags & 1) != 0;
    add("SPLINE", s);
  }
  Spline* spline() {
    if (target_->entities.empty()) return nullptr;
    return std::get_if<Spline>(&target_->entities.back().shape);
  }
  void addControlPoint(const DL_ControlPointData& d) override {
    if (Spline* s = spline()) {
      s->ctrl.push_back({d.x, d.y});
      s->weights.push_back(d.w);
    }
  }
  void addFitPoint(const DL_FitPointData& d) override {
    if (Spline* s = spline()) s->fit.push_back({d.x, d.y});
  }
  void addKnot(const DL_KnotData& d) override {
    if (Spline* s = spline()) s->knots.push_back(d.k);
  }
  void addInsert(const DL_InsertData& d) override {
    if (!std::isfinite(d.sx) || !std::isfinite(d.sy) || d.sx == 0 || d.sy == 0)
      core::fail(name_, ": INSERT of block ", d.name, " at line ", line(), " on layer ", layer(),
                 " has scale ", d.sx, " x ", d.sy, ": a scale must be non-zero");
    if (d.cols < 1 || d.rows < 1 || double(d.cols) * d.rows > 1e6)
      core::fail(name_, ": INSERT of block ", d.name, " at line ", line(), " on layer ", layer(),
                 " has an array of ", d.cols, " x ", d.rows, " copies");
    Insert in;
    in.block = d.name;
    const Affine rot = rotate_deg(d.angle);
    in.t = scale(d.sx, d.sy).then(rot).then(translate({d.ipx, d.ipy}));
    in.cols = d.cols;
    in.rows = d.rows;
    in.col_step = rot({d.colSp, 0});
    in.row_step = rot({0, d.rowSp});
    if (mirrored()) {
      in.t = in.t.then(kMirrorX);
      in.col_step = kMirrorX(in.col_step);
      in.row_step = kMirrorX(in.row_step);
    }
    add("INSERT", in);
  }

  void addPoint(const DL_PointData&) override { other("POINT"); }
  void addXLine(const DL_XLineData&) override { other("XLINE"); }
  void addRay(const DL_RayData&) override { other("RAY"); }
  void addTrace(const DL_TraceData&) override { other("TRACE"); }
  void add3dFace(const DL_3dFaceData&) override { other("3DFACE"); }
  void addSolid(const DL_SolidData&) override { other("SOLID"); }
  void addMText(const DL_MTextData&) override { other("MTEXT"); }
  void addText(const DL_TextData&) override { other("TEXT"); }
  void addArcAlignedText(const DL_ArcAlignedTextData&) override { other("ARCALIGNEDTEXT"); }
  void addAttribute(const DL_AttributeData&) override { other("ATTRIB"); }
  void addDimAlign(const DL_DimensionData&, const DL_DimAlignedData&) override {
    other("DIMENSION");
  }
  void addDimLinear(const DL_DimensionData&, const DL_DimLinearData&) override {
    other("DIMENSION");
  }
  void addDimRadial(const DL_DimensionData&, const DL_DimRadialData&) override {
    other("DIMENSION");
  }
  void addDimDiametric(const DL_DimensionData&, const DL_DimDiametricData&) override {
    other("DIMENSION");
  }
  void addDimAngular(const DL_DimensionData&, const DL_DimAngular2LData&) override {
    other("DIMENSION");
  }
  void addDimAngular3P(const DL_DimensionData&, const DL_DimAngular3PData&) override {
    other("DIMENSION");
  }
  void addDimOrdinate(const DL_DimensionData&, const DL_DimOrdinateData&) override {
    other("DIMENSION");
  }
  void addLeader(const DL_LeaderData&) override { other("LEADER"); }
  void addHatch(const DL_HatchData&) override { other("HATCH"); }
  void addImage(const DL_ImageData&) override { other("IMAGE"); }

 private:
  void positive_radius(const char* type, double r) {
    if (!(r > 0) || !std::isfinite(r))
      core::fail(name_, ": ", type, " at line ", line(), " on layer ", layer(), " has radius ", r,
                 ": expected a positive radius");
  }
  static Arc mirror(Arc a) {  // x -> -x: the angle t becomes pi - t, the sweep runs backwards
    a.c.x = -a.c.x;
    a.start = kPi - a.start;
    a.sweep = -a.sweep;
    return a;
  }
};

// Expands and flattens the entities of one space into the drawing.
class Expander {
 public:
  Expander(const Reader& r, DxfDrawing& out, const std::set<std::string>& keep, double tol)
      : r_(r), out_(out), keep_(keep), tol_(tol) {}

  void space(const Block& b, const Affine& t, const std::string& inherited, int depth,
             const std::string& via) {
    for (const auto& [type, layer] : b.other_list) {
      const std::string& l = layer == "0" && !inherited.empty() ? inherited : layer;
      tally(type, l, via);
    }
    for (const Entity& e : b.entities) {
      const std::string layer = e.layer == "0" && !inherited.empty() ? inherited : e.layer;
      if (const Insert* in = std::get_if<Insert>(&e.shape)) {
        insert(e, *in, t, layer, depth, via);
        continue;
      }
      tally(e.type, layer, via);
      if (!keep_.count(layer)) continue;
      DxfPath p;
      p.layer = layer;
      p.entity = e.type + via;
      p.line = e.line;
      flatten(e, t, p);
      finish(std::move(p));
    }
  }

 private:
  void tally(const std::string& type, const std::string& layer, const std::string& via) {
    if (++out_.entities > bounds::kMaxDxfEntities)
      core::fail(r_.name_, ": more than ", bounds::kMaxDxfEntities, " entities once blocks are ",
                 "expanded (", type, via, " on layer ", layer,
                 "): a block inserted too often; split the drawing or explode fewer copies");
    DxfLayer& l = out_.layers[layer];
    if (l.name.empty()) l.name = layer;
    ++l.entities[type];
  }

  void insert(const Entity& e, const Insert& in, const Affine& t, const std::string& layer,
              int depth, const std::string& via) {
    tally("INSERT", layer, via);
    const auto it = r_.blocks.find(in.block);
    if (it == r_.blocks.end())
      core::fail(r_.name_, ": INSERT at line ", e.line, " on layer ", layer, " names block ",
                 in.block, ", which the drawing does not define");
    if (depth >= bounds::kMaxDxfBlockDepth ||
        std::find(stack_.begin(), stack_.end(), in.block) != stack_.end())
      core::fail(r_.name_, ": INSERT at line ", e.line, " on layer ", layer, " of block ", in.block,
                 via, ": blocks nested ", depth + 1, " deep",
                 std::find(stack_.begin(), stack_.end(), in.block) != stack_.end()
                     ? " (the block is inserted inside itself)"
                     : "",
                 "; at most ", bounds::kMaxDxfBlockDepth);
    stack_.push_back(in.block);
    const Block& b = it->second;
    const std::string inner = core::str_cat(" in block ", in.block);
    for (int i = 0; i < in.cols; ++i)
      for (int j = 0; j < in.rows; ++j) {
        const Vec2 off = double(i) * in.col_step + double(j) * in.row_step;
        const Affine m = translate(-1.0 * b.base).then(in.t).then(translate(off)).then(t);
        space(b, m, layer, depth + 1, via.empty() ? inner : via);
      }
    stack_.pop_back();
  }

  void flatten(const Entity& e, const Affine& t, DxfPath& p) {
    const double tol = tol_ / std::max(1e-12, t.stretch());  // in block units
    std::vector<Vec2> pts;
    if (const Line* l = std::get_if<Line>(&e.shape)) {
      pts = {l->a, l->b};
    } else if (const Poly* q = std::get_if<Poly>(&e.shape)) {
      p.closed = q->closed;
      if (q->pts.empty()) return;
      pts.push_back(q->pts[0]);
      const std::size_t n = q->pts.size();
      for (std::size_t i = 0; i + 1 < n + (q->closed ? 1 : 0); ++i)
        bulge_chain(pts, q->pts[i], q->pts[(i + 1) % n], q->bulges[i], tol);
      if (q->closed) pts.pop_back();  // the chain returned to the first vertex
    } else if (const Arc* a = std::get_if<Arc>(&e.shape)) {
      const bool full = std::abs(std::abs(a->sweep) - 2 * kPi) < 1e-12;
      p.closed = full;
      pts.push_back({a->c.x + a->r * std::cos(a->start), a->c.y + a->r * std::sin(a->start)});
      arc_chain(pts, a->c, a->r, a->start, a->sweep, tol);
      if (full) pts.pop_back();
    } else if (const Ellipse* el = std::get_if<Ellipse>(&e.shape)) {
      const Vec2 minor{-el->major.y * el->ratio, el->major.x * el->ratio};
      const auto f = [&](double u) {
        return el->c + std::cos(u) * el->major + std::sin(u) * minor;
      };
      // Files write 2 pi with 6 to 10 digits: within 1e-6 rad the ellipse is whole.
      const bool full = el->t1 - el->t0 >= 2 * kPi - 1e-6;
      p.closed = full;
      const int n = 32;
      pts.push_back(f(el->t0));
      for (int k = 1; k <= n; ++k) {
        const double u0 = el->t0 + (el->t1 - el->t0) * (k - 1) / n;
        const double u1 = el->t0 + (el->t1 - el->t0) * k / n;
        refine(pts, f, u0, f(u0), u1, f(u1), tol, 12);
      }
      if (full) pts.pop_back();
    } else if (const Spline* s = std::get_if<Spline>(&e.shape)) {
      spline(*s, e, tol, pts);
      p.closed = s->closed || (pts.size() > 2 && norm(pts.front() - pts.back()) <= tol);
      if (p.closed && pts.size() > 2 && norm(pts.front() - pts.back()) <= tol) pts.pop_back();
    }
    p.points.reserve(pts.size());
    for (const Vec2& v : pts) p.points.push_back(t(v));
  }

  void spline(const Spline& s, const Entity& e, double tol, std::vector<Vec2>& pts) {
    if (s.ctrl.empty()) {
      // Fit points only: drawn through them with straight chords (the curve CAD would compute
      // from the end tangents is not in the file).
      if (s.fit.size() < 2)
        core::fail(r_.name_, ": SPLINE at line ", e.line, " on layer ", e.layer, " has ",
                   s.fit.size(), " fit points and no control points");
      pts = s.fit;
      return;
    }
    const std::size_t n = s.ctrl.size(), p = std::size_t(s.degree);
    if (n < p + 1 || s.knots.size() != n + p + 1)
      core::fail(r_.name_, ": SPLINE at line ", e.line, " on layer ", e.layer, " of degree ", p,
                 " has ", n, " control points and ", s.knots.size(), " knots: expected at least ",
                 p + 1, " control points and control points + degree + 1 knots");
    for (std::size_t i = 1; i < s.knots.size(); ++i)
      if (!(s.knots[i] >= s.knots[i - 1]))
        core::fail(r_.name_, ": SPLINE at line ", e.line, " on layer ", e.layer, ": knot ", i + 1,
                   " (", s.knots[i], ") is below the one before");
    for (double w : s.weights)
      if (!(w > 0))
        core::fail(r_.name_, ": SPLINE at line ", e.line, " on layer ", e.layer, ": weight ", w,
                   " is not positive");
    const double u0 = s.knots[p], u1 = s.knots[n];
    if (!(u1 > u0))
      core::fail(r_.name_, ": SPLINE at line ", e.line, " on layer ", e.layer,
                 ": its knots span no interval");
    const auto f = [&](double u) { return nurbs_point(s, std::min(u, u1)); };
    pts.push_back(f(u0));
    // Each knot span in 4 pieces, each bisected until within the tolerance.
    for (std::size_t k = p; k < n; ++k) {
      const double a = s.knots[k], b = s.knots[k + 1];
      if (b <= a) continue;
      for (int q = 0; q < 4; ++q) {
        const double v0 = a + (b - a) * q / 4, v1 = a + (b - a) * (q + 1) / 4;
        refine(pts, f, v0, f(v0), v1, f(v1), tol, 12);
      }
    }
  }

  void finish(DxfPath p) {
    if (p.points.empty()) return;
    // mm and cm: divide by 1000 and 100 (correctly rounded, as the CSV reader does) rather than
    // multiply by 0.001: walls that meet in the drawing then meet exactly in metres too, and
    // the exact polygon stage sees no slivers of 1e-15 m.
    const double per_m = 1 / out_.unit_m;
    const bool divide = std::abs(per_m - std::round(per_m)) < 1e-9 && per_m > 1;
    for (Vec2& v : p.points) {
      v = divide ? Vec2{v.x / std::round(per_m), v.y / std::round(per_m)} : out_.unit_m * v;
      if (!core::limits::kCoordinate.contains(v.x) || !core::limits::kCoordinate.contains(v.y))
        core::fail(r_.name_, ": ", p.entity, " at line ", p.line, " on layer ", p.layer,
                   " reaches (", v.x, ", ", v.y, ") m, outside +-", core::limits::kCoordinate.max,
                   " m: check the drawing's units (", out_.units,
                   ") or move the plan near the origin");
    }
    vertices_ += p.points.size();
    if (vertices_ > bounds::kMaxDenseVertices)
      core::fail(r_.name_, ": more than ", bounds::kMaxDenseVertices,
                 " vertices once curves are flattened (", p.entity, " at line ", p.line,
                 " on layer ", p.layer, "); raise the tolerance or draw fewer layers");
    DxfLayer& l = out_.layers[p.layer];
    ++l.paths;
    for (const Vec2& v : p.points) {
      l.min = {std::min(l.min.x, v.x), std::min(l.min.y, v.y)};
      l.max = {std::max(l.max.x, v.x), std::max(l.max.y, v.y)};
    }
    out_.paths.push_back(std::move(p));
  }

  const Reader& r_;
  DxfDrawing& out_;
  const std::set<std::string>& keep_;
  double tol_;
  std::vector<std::string> stack_;
  std::size_t vertices_ = 0;
};

// $INSUNITS (AutoCAD DXF Reference, HEADER section): the codes of lengths a floor plan is
// drawn in. The others (miles, kilometres, microns, astronomical units, ...) are refused.
std::optional<std::pair<double, std::string>> insunits(int code) {
  switch (code) {
    case 1:
      return std::pair{0.0254, std::string("in")};
    case 2:
      return std::pair{0.3048, std::string("ft")};
    case 4:
      return std::pair{0.001, std::string("mm")};
    case 5:
      return std::pair{0.01, std::string("cm")};
    case 6:
      return std::pair{1.0, std::string("m")};
    case 14:
      return std::pair{0.1, std::string("dm")};
    default:
      return std::nullopt;
  }
}

void refuse_binary_or_empty(std::string_view head, const std::string& name) {
  if (head.starts_with("AutoCAD Binary DXF"))
    core::fail(name, ": a binary DXF; dxflib reads ASCII DXF only: save the drawing as ASCII ",
               "DXF (AutoCAD: SAVEAS, DXF, Options: ASCII; LibreCAD and QCAD write ASCII)");
  if (head.empty()) core::fail(name, ": the file is empty, not a DXF drawing");
}

// After dxflib has read every group: the checks of the whole file, the units, the layers, and
// the expansion of the model space.
DxfDrawing finish_read(Reader& r, const DxfReadOptions& opt) {
  const std::string& name = r.name_;
  r.flush_poly();
  if (!r.eof_)
    core::fail(name, ": the drawing ends at line ", 2 * r.pairs_, " without its EOF group",
               r.current_type_.empty()
                   ? ""
                   : core::str_cat(" (the last entity, ", r.current_type_, " at line ",
                                   2 * r.zero_pair_ - 1, ", may be cut off)"),
               ": the file is truncated or not a DXF drawing; export it again");

  DxfDrawing out;
  out.source = name;
  if (opt.unit_m) {
    core::limits::kCellSize.check(*opt.unit_m, "--units");
    out.unit_m = *opt.unit_m;
    out.units = core::str_cat("--units ", *opt.unit_m, " m");
  } else if (r.insunits_ < 0 || r.insunits_ == 0) {
    core::fail(name, ": the drawing does not say its units (",
               r.insunits_ < 0 ? "no $INSUNITS in its header" : "$INSUNITS 0, unitless",
               "): give --units mm, cm, dm, m, in or ft");
  } else if (const auto u = insunits(r.insunits_)) {
    out.unit_m = u->first;
    out.units = core::str_cat("$INSUNITS ", r.insunits_, " (", u->second, ")");
  } else {
    core::fail(name, ": $INSUNITS ", r.insunits_,
               " is not a length a floor plan is drawn in (1 in, 2 ft, 4 mm, 5 cm, 6 m, 14 dm); "
               "give --units to say what one drawing unit is");
  }

  // A layer entities use without a LAYER table entry exists, and is on (nothing says it is off).
  for (const std::string& n : r.used_)
    if (!r.layers.count(n)) r.layers[n].name = n;
  for (const auto& [n, l] : r.layers) out.layers[n] = l;
  std::set<std::string> keep;
  if (opt.layers.empty()) {
    for (const auto& [n, l] : r.layers)
      if (!l.off && !l.frozen) keep.insert(n);
  } else {
    for (const std::string& n : opt.layers) {
      const auto it = r.layers.find(n);
      if (it == r.layers.end()) {
        std::string known;
        for (const auto& [k, l] : r.layers) known += core::str_cat(known.empty() ? "" : ", ", k);
        core::fail(name, ": layer ", n,
                   " is not in the drawing (its layers: ", known.empty() ? "none" : known,
                   "; `map-tools layers ", name, "` lists them with what they hold)");
      }
      if (it->second.off || it->second.frozen)
        core::fail(name, ": layer ", n, " is ", it->second.frozen ? "frozen" : "off",
                   " in the drawing: turn it on (or thaw it) in CAD if it holds the walls");
      keep.insert(n);
    }
  }
  Expander x(r, out, keep, opt.tolerance_m / out.unit_m);
  x.space(r.model, Affine{}, "", 0, "");
  for (const std::string& n : opt.layers)
    if (out.layers[n].paths == 0)
      core::fail(name, ": layer ", n, " holds no curve (",
                 out.layers[n].entity_count() == 0
                     ? std::string("it is empty")
                     : core::str_cat(out.layers[n].entity_count(),
                                     " entities, none a LINE, polyline, ARC, CIRCLE, ELLIPSE "
                                     "or SPLINE"),
                 "): choose the layer the walls are drawn on (`map-tools layers ", name, "`)");
  return out;
}

}  // namespace

std::size_t DxfLayer::entity_count() const {
  std::size_t n = 0;
  for (const auto& [type, k] : entities) n += k;
  return n;
}

double dxf_unit_m(const std::string& name, const std::string& what) {
  for (int code : {4, 5, 14, 6, 1, 2})
    if (insunits(code)->second == name) return insunits(code)->first;
  core::fail(what, ": unknown unit '", name, "': expected mm, cm, dm, m, in or ft");
}

DxfDrawing read_dxf(const std::filesystem::path& path, const DxfReadOptions& opt) {
  const std::string name = path.string();
  bounds::kTolerance.check(opt.tolerance_m, "DXF flattening tolerance (--tolerance)");
  {
    std::ifstream f(path, std::ios::binary);
    if (!f) core::fail(name, ": cannot open the DXF drawing");
    char head[22] = {};
    f.read(head, sizeof head);
    refuse_binary_or_empty(std::string_view(head, std::size_t(f.gcount())), name);
  }
  Reader r(name);
  DL_Dxf dxf;
  if (!dxf.in(name, &r)) core::fail(name, ": cannot open the DXF drawing");
  return finish_read(r, opt);
}

DxfDrawing parse_dxf(std::string_view text, const std::string& name, const DxfReadOptions& opt) {
  bounds::kTolerance.check(opt.tolerance_m, "DXF flattening tolerance (--tolerance)");
  refuse_binary_or_empty(text.substr(0, 22), name);
  Reader r(name);
  DL_Dxf dxf;
  std::istringstream in{std::string(text)};
  if (!dxf.in(in, &r)) core::fail(name, ": cannot read the DXF drawing");
  return finish_read(r, opt);
}

}  // namespace floorcast::maptools

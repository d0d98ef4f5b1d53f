// The DXF reader and the maps built from it, on small drawings written here group by group.
#include "floorcast/maptools/dxf.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "floorcast/core/error.hpp"
#include "floorcast/maptools/dxf_maps.hpp"
#include "floorcast/testing/testing.hpp"

namespace floorcast::maptools {
namespace {

using core::Vec2;
using floorcast::testing::TempDir;
using floorcast::testing::write_text;
namespace fs = std::filesystem;

// A drawing: header with $INSUNITS (or none), a layer table, blocks, entities.
struct Drawing {
  int insunits = 6;
  std::string layers, blocks, entities;
  void layer(const std::string& name, int colour = 7, int flags = 0) {
    layers += "0\nLAYER\n2\n" + name + "\n70\n" + std::to_string(flags) + "\n62\n" +
              std::to_string(colour) + "\n";
  }
  std::string text(bool eof = true) const {
    std::string s = "0\nSECTION\n2\nHEADER\n";
    if (insunits >= 0) s += "9\n$INSUNITS\n70\n" + std::to_string(insunits) + "\n";
    s += "0\nENDSEC\n0\nSECTION\n2\nTABLES\n0\nTABLE\n2\nLAYER\n" + layers +
         "0\nENDTAB\n0\nENDSEC\n0\nSECTION\n2\nBLOCKS\n" + blocks +
         "0\nENDSEC\n0\nSECTION\n2\nENTITIES\n" + entities + "0\nENDSEC\n";
    if (eof) s += "0\nEOF\n";
    return s;
  }
};

std::string n(double v) { return core::str_cat(v); }

std::string rect(const std::string& layer, double x0, double y0, double x1, double y1) {
  return "0\nLWPOLYLINE\n8\n" + layer + "\n90\n4\n70\n1\n10\n" + n(x0) + "\n20\n" + n(y0) +
         "\n10\n" + n(x1) + "\n20\n" + n(y0) + "\n10\n" + n(x1) + "\n20\n" + n(y1) + "\n10\n" +
         n(x0) + "\n20\n" + n(y1) + "\n";
}
std::string line(const std::string& layer, Vec2 a, Vec2 b) {
  return "0\nLINE\n8\n" + layer + "\n10\n" + n(a.x) + "\n20\n" + n(a.y) + "\n11\n" + n(b.x) +
         "\n21\n" + n(b.y) + "\n";
}
std::string circle(const std::string& layer, Vec2 c, double r, bool mirrored = false) {
  return "0\nCIRCLE\n8\n" + layer + "\n10\n" + n(c.x) + "\n20\n" + n(c.y) + "\n40\n" + n(r) + "\n" +
         (mirrored ? "230\n-1\n" : "");
}

class Dxf : public ::testing::Test {
 protected:
  fs::path write(const Drawing& d, const std::string& name = "plan.dxf", bool eof = true) {
    const fs::path p = dir / name;
    write_text(p, d.text(eof));
    return p;
  }
  DxfDrawing read(const Drawing& d, std::vector<std::string> layers = {}) {
    DxfReadOptions o;
    o.layers = std::move(layers);
    return read_dxf(write(d), o);
  }
  void refused(const Drawing& d, std::vector<std::string> layers, std::vector<std::string> needles,
               bool eof = true) {
    DxfReadOptions o;
    o.layers = std::move(layers);
    const fs::path p = write(d, "bad.dxf", eof);
    try {
      read_dxf(p, o);
      ADD_FAILURE() << "accepted";
    } catch (const core::Error& e) {
      for (const auto& s : needles)
        EXPECT_NE(std::string(e.what()).find(s), std::string::npos) << s << " not in: " << e.what();
    }
  }
  TempDir tmp;
  fs::path dir = tmp.path();
};

TEST_F(Dxf, ReadsPolylinesLinesAndUnits) {
  Drawing d;
  d.insunits = 4;  // mm
  d.layer("WALLS");
  d.entities = rect("WALLS", 0, 0, 4000, 3000) + line("WALLS", {0, 0}, {1000, 500});
  const DxfDrawing r = read(d, {"WALLS"});
  EXPECT_EQ(r.unit_m, 0.001);
  ASSERT_EQ(r.paths.size(), 2u);
  EXPECT_TRUE(r.paths[0].closed);
  EXPECT_EQ(r.paths[0].points.size(), 4u);
  EXPECT_EQ(r.paths[0].points[2], (Vec2{4, 3}));
  EXPECT_EQ(r.paths[0].entity, "LWPOLYLINE");
  EXPECT_FALSE(r.paths[1].closed);
  EXPECT_EQ(r.paths[1].points[1], (Vec2{1, 0.5}));
  // Lines of the file: the LWPOLYLINE's "0" is the first group of ENTITIES.
  const std::string t = d.text();
  const auto line_of = [&](const std::string& what) {
    return 1 + int(std::count(t.begin(), t.begin() + std::ptrdiff_t(t.find(what)), '\n'));
  };
  EXPECT_EQ(r.paths[0].line, line_of("0\nLWPOLYLINE"));
  EXPECT_EQ(r.paths[1].line, line_of("0\nLINE"));
  EXPECT_EQ(r.layers.at("WALLS").entities.at("LWPOLYLINE"), 1u);
}

TEST_F(Dxf, UnitsOverrideAndRefusals) {
  Drawing d;
  d.insunits = -1;
  d.layer("W");
  d.entities = rect("W", 0, 0, 400, 300);
  refused(d, {}, {"bad.dxf", "does not say its units", "--units"});
  d.insunits = 0;
  refused(d, {}, {"unitless", "--units"});
  d.insunits = 7;  // kilometres
  refused(d, {}, {"$INSUNITS 7", "--units"});
  DxfReadOptions o;
  o.unit_m = dxf_unit_m("cm", "--units");
  const DxfDrawing r = read_dxf(write(d), o);
  EXPECT_EQ(r.paths[0].points[2], (Vec2{4, 3}));
  EXPECT_THROW(dxf_unit_m("furlong", "--units"), core::Error);
  EXPECT_NEAR(dxf_unit_m("ft", "--units"), 0.3048, 1e-15);
}

TEST_F(Dxf, BulgesArcsCirclesEllipsesWithinTheTolerance) {
  Drawing d;
  d.layer("W");
  // A 2 m x 2 m square whose top edge is a semicircle (bulge 1) of radius 1 about (1, 2).
  d.entities =
      "0\nLWPOLYLINE\n8\nW\n90\n4\n70\n1\n10\n0\n20\n0\n10\n2\n20\n0\n10\n2\n20\n2\n42\n1\n10\n0\n"
      "20\n2\n" +
      circle("W", {5, 5}, 1.5) + circle("W", {-5, 5}, 1, true) +
      "0\nARC\n8\nW\n10\n0\n20\n10\n40\n2\n50\n0\n51\n90\n" +
      "0\nELLIPSE\n8\nW\n10\n10\n20\n0\n11\n3\n21\n0\n40\n0.5\n41\n0\n42\n" +
      n(2 * std::numbers::pi) + "\n";
  DxfReadOptions o;
  o.tolerance_m = 0.002;
  const DxfDrawing r = read_dxf(write(d), o);
  ASSERT_EQ(r.paths.size(), 5u);
  // The bulged edge runs above y = 2, up to the top of the semicircle at (1, 3).
  double top = 0;
  for (const Vec2& v : r.paths[0].points) {
    top = std::max(top, v.y);
    if (v.y > 2) {
      EXPECT_NEAR(norm(v - Vec2{1, 2}), 1.0, 1e-9);
    }
  }
  EXPECT_NEAR(top, 3.0, 0.002);
  const auto check_circle = [](const DxfPath& p, Vec2 c, double radius, double tol) {
    EXPECT_TRUE(p.closed);
    for (std::size_t i = 0; i < p.points.size(); ++i) {
      EXPECT_NEAR(norm(p.points[i] - c), radius, 1e-9);
      // The chord's midpoint is within the tolerance of the circle.
      const Vec2 m = 0.5 * (p.points[i] + p.points[(i + 1) % p.points.size()]);
      EXPECT_LE(radius - norm(m - c), tol + 1e-12);
    }
  };
  check_circle(r.paths[1], {5, 5}, 1.5, 0.002);
  check_circle(r.paths[2], {5, 5}, 1, 0.002);  // mirrored: the OCS centre's x is negated
  EXPECT_FALSE(r.paths[3].closed);
  EXPECT_NEAR(r.paths[3].points.front().x, 2, 1e-12);  // from angle 0 ...
  EXPECT_NEAR(r.paths[3].points.back().y, 12, 1e-12);  // ... to 90 degrees
  EXPECT_TRUE(r.paths[4].closed) << r.paths[4].entity << " " << r.paths[4].points.size();
  for (const Vec2& v : r.paths[4].points)
    EXPECT_NEAR(std::pow((v.x - 10) / 3, 2) + std::pow(v.y / 1.5, 2), 1.0, 1e-9);
}

TEST_F(Dxf, MirroredArcRunsTheOtherWay) {
  Drawing d;
  d.layer("W");
  d.entities = "0\nARC\n8\nW\n10\n1\n20\n0\n40\n1\n50\n0\n51\n90\n230\n-1\n";
  const DxfDrawing r = read(d);
  // OCS (2, 0) .. (1, 1) becomes world (-2, 0) .. (-1, 1).
  EXPECT_NEAR(r.paths[0].points.front().x, -2, 1e-12);
  EXPECT_NEAR(r.paths[0].points.back().x, -1, 1e-12);
  EXPECT_NEAR(r.paths[0].points.back().y, 1, 1e-12);
}

TEST_F(Dxf, SplineThroughItsControlPolygon) {
  Drawing d;
  d.layer("W");
  // A clamped quadratic B-spline: from (0, 0) to (2, 0), pulled up towards (1, 2).
  d.entities =
      "0\nSPLINE\n8\nW\n70\n8\n71\n2\n72\n6\n73\n3\n40\n0\n40\n0\n40\n0\n40\n1\n40\n1\n40\n1\n"
      "10\n0\n20\n0\n10\n1\n20\n2\n10\n2\n20\n0\n";
  const DxfDrawing r = read(d);
  ASSERT_EQ(r.paths.size(), 1u);
  const auto& p = r.paths[0].points;
  EXPECT_EQ(p.front(), (Vec2{0, 0}));
  EXPECT_NEAR(norm(p.back() - Vec2{2, 0}), 0, 1e-12);
  // A quadratic Bezier: the top is at t = 1/2, (1, 1).
  double top = 0;
  for (const Vec2& v : p) {
    top = std::max(top, v.y);
    const double t = v.x / 2;  // x is linear in t here
    EXPECT_NEAR(v.y, 4 * t * (1 - t), 1e-9);
  }
  EXPECT_NEAR(top, 1.0, 0.005);
}

TEST_F(Dxf, BlocksNestedScaledRotatedMirroredOnTheInsertsLayer) {
  Drawing d;
  d.layer("W");
  d.layer("OTHER");
  // UNIT: a unit square on layer 0; NEST: UNIT inserted at (1, 0); a LINE on OTHER stays there.
  d.blocks = "0\nBLOCK\n8\n0\n2\nUNIT\n70\n0\n10\n0\n20\n0\n" + rect("0", 0, 0, 1, 1) +
             "0\nENDBLK\n8\n0\n0\nBLOCK\n8\n0\n2\nNEST\n70\n0\n10\n0\n20\n0\n" +
             "0\nINSERT\n8\n0\n2\nUNIT\n10\n1\n20\n0\n" + line("OTHER", {0, 0}, {1, 0}) +
             "0\nENDBLK\n8\n0\n";
  d.entities = "0\nINSERT\n8\nW\n2\nUNIT\n10\n10\n20\n0\n41\n2\n42\n3\n50\n90\n" +        // rotated
               std::string("0\nINSERT\n8\nW\n2\nUNIT\n10\n20\n20\n0\n41\n-1\n42\n1\n") +  // mirror
               "0\nINSERT\n8\nW\n2\nNEST\n10\n30\n20\n0\n41\n2\n42\n2\n";                 // nested
  const DxfDrawing r = read(d);
  ASSERT_EQ(r.paths.size(), 4u);
  const auto box = [](const DxfPath& p) {
    Vec2 lo{1e9, 1e9}, hi{-1e9, -1e9};
    for (const Vec2& v : p.points)
      lo = {std::min(lo.x, v.x), std::min(lo.y, v.y)},
      hi = {std::max(hi.x, v.x), std::max(hi.y, v.y)};
    return std::pair{lo, hi};
  };
  // Scaled 2 x 3, turned a quarter: x in [10 - 3, 10], y in [0, 2].
  EXPECT_EQ(box(r.paths[0]), (std::pair{Vec2{7, 0}, Vec2{10, 2}}));
  EXPECT_EQ(r.paths[0].layer, "W");
  EXPECT_EQ(r.paths[0].entity, "LWPOLYLINE in block UNIT");
  EXPECT_EQ(box(r.paths[1]), (std::pair{Vec2{19, 0}, Vec2{20, 1}}));
  // Nested: UNIT at (1, 0) in NEST, NEST scaled by 2 at (30, 0): [32, 34] x [0, 2].
  EXPECT_EQ(box(r.paths[2]), (std::pair{Vec2{32, 0}, Vec2{34, 2}}));
  EXPECT_EQ(r.paths[3].layer, "OTHER");  // its own layer, not the insert's
  EXPECT_EQ(box(r.paths[3]), (std::pair{Vec2{30, 0}, Vec2{32, 0}}));
  EXPECT_EQ(r.layers.at("W").entities.at("INSERT"), 4u);  // 3 + the one inside NEST
}

TEST_F(Dxf, BlockInsertedInItselfIsRefused) {
  Drawing d;
  d.layer("W");
  d.blocks =
      "0\nBLOCK\n8\n0\n2\nLOOP\n70\n0\n10\n0\n20\n0\n0\nINSERT\n8\n0\n2\nLOOP\n10\n1\n20\n0\n"
      "0\nENDBLK\n8\n0\n";
  d.entities = "0\nINSERT\n8\nW\n2\nLOOP\n10\n0\n20\n0\n";
  refused(d, {}, {"block LOOP", "inside itself", "line"});
  d.entities = "0\nINSERT\n8\nW\n2\nMISSING\n10\n0\n20\n0\n";
  refused(d, {}, {"MISSING", "does not define", "layer W"});
}

TEST_F(Dxf, LayersOffFrozenMissingEmpty) {
  Drawing d;
  d.layer("W");
  d.layer("OFF", -7);
  d.layer("FROZEN", 7, 1);
  d.layer("EMPTY");
  d.layer("TEXT");
  d.entities = rect("W", 0, 0, 1, 1) + rect("OFF", 0, 0, 5, 5) + rect("FROZEN", 0, 0, 6, 6) +
               "0\nTEXT\n8\nTEXT\n10\n0\n20\n0\n40\n1\n1\nHello\n";
  const DxfDrawing all = read(d);
  ASSERT_EQ(all.paths.size(), 1u);  // off and frozen are not drawn
  EXPECT_EQ(all.paths[0].layer, "W");
  EXPECT_TRUE(all.layers.at("OFF").off);
  EXPECT_TRUE(all.layers.at("FROZEN").frozen);
  EXPECT_EQ(all.layers.at("OFF").entity_count(), 1u);  // still counted
  refused(d, {"WALS"}, {"layer WALS is not in the drawing", "W", "map-tools layers"});
  refused(d, {"OFF"}, {"layer OFF is off"});
  refused(d, {"FROZEN"}, {"layer FROZEN is frozen"});
  refused(d, {"EMPTY"}, {"layer EMPTY holds no curve", "empty"});
  refused(d, {"TEXT"}, {"layer TEXT holds no curve", "1 entities"});
}

TEST_F(Dxf, TruncatedBinaryAndFarCoordinatesAreRefused) {
  Drawing d;
  d.layer("W");
  d.entities = rect("W", 0, 0, 1, 1) + line("W", {0, 0}, {1e12, 0});
  refused(d, {}, {"LINE at line", "layer W", "1e+12", "units"});
  d.entities = rect("W", 0, 0, 1, 1);
  refused(d, {}, {"without its EOF", "truncated"}, false);
  {
    const fs::path p = dir / "cut.dxf";
    const std::string t = d.text();
    write_text(p, t.substr(0, t.find("10\n1\n20\n1")));
    EXPECT_THROW(read_dxf(p, {}), core::Error);
  }
  const fs::path bin = dir / "binary.dxf";
  write_text(bin, std::string("AutoCAD Binary DXF\r\n\x1a\0", 22) + "\x00\x00SECTION");
  try {
    read_dxf(bin, {});
    ADD_FAILURE();
  } catch (const core::Error& e) {
    EXPECT_NE(std::string(e.what()).find("binary DXF"), std::string::npos) << e.what();
  }
  write_text(dir / "empty.dxf", "");
  EXPECT_THROW(read_dxf(dir / "empty.dxf", {}), core::Error);
}

TEST_F(Dxf, AMillionEntitiesAreRefusedEarly) {
  Drawing d;
  d.layer("W");
  std::string many;
  many.reserve(7'000'000);
  for (int i = 0; i < 1'000'000; ++i) many += "0\nLINE\n";
  d.entities = many;
  refused(d, {}, {"more than 500000 entities", "LINE at line"});
  // A block array exploding to a million copies.
  d.blocks = "0\nBLOCK\n8\n0\n2\nB\n70\n0\n10\n0\n20\n0\n" + line("0", {0, 0}, {1, 0}) +
             "0\nENDBLK\n8\n0\n";
  d.entities = "0\nINSERT\n8\nW\n2\nB\n10\n0\n20\n0\n70\n1000\n71\n1000\n44\n1\n45\n1\n";
  refused(d, {}, {"more than 500000 entities once blocks are expanded", "in block B"});
}

TEST_F(Dxf, PiecesChainIntoOutlinesAndOpenChainsAreNamed) {
  Drawing d;
  d.layer("W");
  // A 4 x 3 room drawn as four LINEs in mixed directions, and an ARC + LINE half disc.
  d.entities = line("W", {0, 0}, {4, 0}) + line("W", {4, 3}, {4, 0}) + line("W", {4, 3}, {0, 3}) +
               line("W", {0, 0}, {0, 3}) + "0\nARC\n8\nW\n10\n10\n20\n0\n40\n1\n50\n0\n51\n180\n" +
               line("W", {9, 0}, {11, 0});
  const DxfDrawing r = read(d);
  const std::vector<Polyline> o = dxf_outlines(r, {"W"});
  ASSERT_EQ(o.size(), 2u);
  EXPECT_EQ(o[0].points.size(), 4u);
  EXPECT_NE(o[0].id.find("4 pieces"), std::string::npos) << o[0].id;
  EXPECT_NE(o[1].id.find("2 pieces"), std::string::npos);
  d.entities += line("W", {20, 0}, {21, 0}) + line("W", {21, 0}, {21, 1});
  const DxfDrawing open = read(d);
  try {
    dxf_outlines(open, {"W"});
    ADD_FAILURE();
  } catch (const core::Error& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("stays open from (20, 0) to (21, 1)"), std::string::npos) << m;
    EXPECT_NE(m.find("layer W"), std::string::npos) << m;
  }
}

TEST_F(Dxf, GridCellsAreThoseWhollyInsideTheFreeSpace) {
  // A 1 x 1 m free square from (0.02, 0.02) at 10 cm cells: the cells of the first row and
  // column are cut by the walls, the rest are free; an edge along a cell side cuts nothing.
  artifacts::PolygonWithHoles sq;
  sq.outer = {{0.02, 0.02}, {1.0, 0.02}, {1.0, 1.0}, {0.02, 1.0}};
  const core::GridGeometry g(11, 11, 0.1);
  const artifacts::OccupancyGrid grid = rasterize_free_space({sq}, g);
  for (int r = 0; r < 11; ++r)
    for (int c = 0; c < 11; ++c) {
      const bool free = r >= 1 && r <= 9 && c >= 1 && c <= 9;
      EXPECT_EQ(grid.at({r, c}) == artifacts::Cell::Free, free) << r << "," << c;
    }
}

TEST_F(Dxf, GridAndNavmeshAgreeAndZonesGiveTheSameFreeSpace) {
  // Two rooms 4 x 3 side by side, a party wall with a doorway and a pillar: on OUTLINE the
  // rooms' outer face, on ZONES the two rooms (touching along the party wall's middle).
  Drawing d;
  d.layer("WALLS");
  d.layer("ZONES");
  d.layer("OUTLINE");
  d.entities = rect("WALLS", 4.05, 0.1, 4.15, 2.0) + circle("WALLS", {2, 1.5}, 0.3) +
               rect("ZONES", 0.1, 0.1, 4.1, 3.1) + rect("ZONES", 4.1, 0.1, 8.1, 3.1) +
               rect("OUTLINE", 0.1, 0.1, 8.1, 3.1);
  const fs::path p = write(d);
  DxfMapOptions o;
  o.navmesh.erosion_m = 0.2;
  DxfMapOptions z = o;
  z.layers = {"WALLS"};
  z.free_layers = {"ZONES"};
  const DxfMaps zones = build_dxf_maps(p, z);
  DxfMapOptions b = o;
  b.layers = {"WALLS", "OUTLINE"};
  const DxfMaps outline = build_dxf_maps(p, b);
  const auto area = [](const DxfMaps& m) {
    double a = 0;
    for (const auto& q : m.build.mesh.free_space) {
      a += std::abs(signed_area(q.outer));
      for (const auto& h : q.holes) a -= std::abs(signed_area(h));
    }
    return a;
  };
  const double want = 8.0 * 3.0 - 0.1 * 1.9 - std::numbers::pi * 0.09;
  EXPECT_NEAR(area(zones), want, 0.01);
  EXPECT_NEAR(area(outline), area(zones), 1e-9);
  EXPECT_NE(zones.build.outline.find("union of 2 regions"), std::string::npos);

  // The grid job and the polygons job on the same options agree.
  DxfGridJob gj;
  gj.dxf = p;
  gj.options = b;
  gj.resolution_m = 0.05;
  gj.out_dir = dir / "out";
  run_dxf_grid_job(gj);
  DxfPolygonsJob pj;
  pj.dxf = p;
  pj.options = b;
  pj.out_dir = dir / "out";
  const std::string line = run_dxf_polygons_job(pj);
  EXPECT_NE(line.find("agrees with grid.h5: IoU 0.9"), std::string::npos) << line;
  const artifacts::OccupancyGrid grid = artifacts::read_grid_file(dir / "out" / "grid.h5").grid;
  const Agreement a = compare_free_space(grid, outline.build.mesh.free_space);
  EXPECT_GT(a.iou, 0.95);
  EXPECT_LE(a.largest_offset_m, 0.05 + 1e-9);
  EXPECT_EQ(a.grid_free, a.both);  // every free cell is free in the polygons
}

TEST_F(Dxf, FailedJobsWriteNothing) {
  Drawing d;
  d.layer("W");
  d.entities = rect("W", 0, 0, 4, 3) + line("W", {1, 1}, {2, 1});
  const fs::path p = write(d);
  DxfGridJob gj;
  gj.dxf = p;
  gj.options.layers = {"W"};
  gj.out_dir = dir / "out";
  EXPECT_THROW(run_dxf_grid_job(gj), core::Error);  // the open LINE
  EXPECT_FALSE(fs::exists(dir / "out"));
  gj.options.layers = {"NOPE"};
  EXPECT_THROW(run_dxf_grid_job(gj), core::Error);
  EXPECT_FALSE(fs::exists(dir / "out"));
  gj.options.layers = {};
  EXPECT_THROW(run_dxf_grid_job(gj), core::Error);  // no layer named
  EXPECT_FALSE(fs::exists(dir / "out"));
}

struct CliRun {
  int status;
  std::string out;
};
CliRun run_cli(const std::string& args) {
  const std::string cmd = std::string(FLOORCAST_MAPTOOLS_EXE) + " " + args + " 2>&1";
  FILE* p = popen(cmd.c_str(), "r");
  std::string out;
  char buf[4096];
  while (std::size_t k = fread(buf, 1, sizeof buf, p)) out.append(buf, k);
  const int status = pclose(p);
  return {WEXITSTATUS(status), out};
}

TEST_F(Dxf, CommandLine) {
  Drawing d;
  d.layer("WALLS");
  d.layer("FURN");
  d.insunits = 5;  // cm
  d.entities = rect("WALLS", 0, 0, 800, 600) + rect("WALLS", 300, 200, 340, 240) +
               rect("FURN", 100, 100, 160, 130) + circle("FURN", {500, 400}, 30);
  const fs::path p = write(d);
  const std::string out = (dir / "out").string();
  CliRun r = run_cli("grid --dxf " + p.string() + " --layers WALLS --res 5cm --out " + out);
  ASSERT_EQ(r.status, 0) << r.out;
  EXPECT_NE(r.out.find("$INSUNITS 5 (cm)"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("160x120 cells @ 0.05 m"), std::string::npos) << r.out;
  r = run_cli("polygons --dxf " + p.string() + " --layers WALLS --erode 10cm --out " + out);
  ASSERT_EQ(r.status, 0) << r.out;
  EXPECT_NE(r.out.find("agrees with grid.h5: IoU"), std::string::npos) << r.out;
  r = run_cli("layers " + p.string() + " --out " + out);
  ASSERT_EQ(r.status, 0) << r.out;
  EXPECT_NE(r.out.find("WALLS: 2 entities (LWPOLYLINE:2)"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("FURN: 2 entities (CIRCLE:1 LWPOLYLINE:1)"), std::string::npos) << r.out;
  EXPECT_TRUE(fs::exists(dir / "out" / "layers.png"));
  // Refusals: one line naming the layer, exit 1, nothing written.
  const std::string bad = (dir / "bad").string();
  r = run_cli("grid --dxf " + p.string() + " --layers WALS --res 5cm --out " + bad);
  EXPECT_EQ(r.status, 1);
  EXPECT_NE(r.out.find("layer WALS is not in the drawing"), std::string::npos) << r.out;
  EXPECT_EQ(std::count(r.out.begin(), r.out.end(), '\n'), 1) << r.out;
  r = run_cli("polygons --dxf " + p.string() + " --layers WALLS --units furlong --out " + bad);
  EXPECT_EQ(r.status, 1);
  EXPECT_NE(r.out.find("unknown unit 'furlong'"), std::string::npos) << r.out;
  // A print's option with a drawing is refused by name, not ignored.
  r = run_cli("grid --dxf " + p.string() + " --layers WALLS --open-doors --res 5cm --out " + bad);
  EXPECT_EQ(r.status, 1);
  EXPECT_NE(r.out.find("grid --dxf: --open-doors is an option for prints"), std::string::npos)
      << r.out;
  r = run_cli("grid --dxf " + p.string() + " --layers WALLS --ink auto --res 5cm --out " + bad);
  EXPECT_EQ(r.status, 1);
  EXPECT_NE(r.out.find("--ink is an option for prints"), std::string::npos) << r.out;
  EXPECT_FALSE(fs::exists(dir / "bad"));
}

}  // namespace
}  // namespace floorcast::maptools

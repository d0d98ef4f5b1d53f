#include "floorcast/maptools/polyline_csv.hpp"

#include <gtest/gtest.h>

#include "floorcast/core/error.hpp"

namespace floorcast::maptools {
namespace {

void expect_error(const std::string& text, const std::string& needle, const std::string& unit = "m",
                  bool explicit_unit = false) {
  try {
    parse_polyline_csv(text, "walls.csv", unit, explicit_unit);
    ADD_FAILURE() << "no error for " << text;
  } catch (const core::Error& e) {
    EXPECT_NE(std::string(e.what()).find(needle), std::string::npos) << e.what();
  }
}

TEST(PolylineCsv, PlainFormWithHeaderBlankLinesAndZ) {
  const auto csv = parse_polyline_csv(
      "X,Y,Z\n0,0,0\n1000,0,0\n1000,500,0\n\n\n2000,0\n2500,0\n2500,300\n", "walls.csv", "mm");
  EXPECT_FALSE(csv.keyed);
  ASSERT_EQ(csv.polylines.size(), 2u);
  EXPECT_EQ(csv.polylines[0].id, "1");
  EXPECT_EQ(csv.polylines[1].id, "2");
  EXPECT_EQ(csv.polylines[0].points[1], (core::Vec2{1.0, 0.0}));
  EXPECT_EQ(csv.polylines[1].points[2], (core::Vec2{2.5, 0.3}));
  EXPECT_EQ(csv.polylines[1].lines[0], 7);
}

TEST(PolylineCsv, KeyedFormWithBulgeAndUnitSuffix) {
  const auto csv = parse_polyline_csv(
      "polyline,x,y,z,bulge\nA,0cm,0cm,0,0\nB,10cm,10cm,0,\nA,100cm,0cm,0,1\nA,100cm,100cm,0,0\n",
      "walls.csv", "m");
  EXPECT_TRUE(csv.keyed);
  EXPECT_EQ(csv.unit, "cm");
  ASSERT_EQ(csv.polylines.size(), 2u);
  EXPECT_EQ(csv.polylines[0].id, "A");
  ASSERT_EQ(csv.polylines[0].points.size(), 3u);
  EXPECT_DOUBLE_EQ(csv.polylines[0].points[1].x, 1.0);
  EXPECT_DOUBLE_EQ(csv.polylines[0].bulges[1], 1.0);
  EXPECT_EQ(csv.polylines[1].points.size(), 1u);
}

TEST(PolylineCsv, BadFieldsNameFileLineAndField) {
  expect_error("0,0\n1,abc\n", "walls.csv:2: field 'y' is not a number");
  expect_error("0,0\nnan,1\n", "walls.csv:2: field 'x' is not finite");
  expect_error("0,0\n1\n", "walls.csv:2");
  expect_error("0m,0m\n1mm,1mm\n", "mixed units");
  expect_error("0m,0m\n1,1\n", "mixed units");
  expect_error("0mm,0mm\n", "mixed units", "m", true);
  expect_error("x,y,colour\n0,0,red\n", "unknown column 'colour'");
  expect_error("", "no polyline rows");
  expect_error("0,0\n1,1ft\n", "unknown unit 'ft'");
  expect_error("polyline,x,y,bulge\nA,0,0,x\n", "bulge");
}

TEST(PolylineCsv, ByteOrderMarkIsAccepted) {
  const PolylineCsv csv = parse_polyline_csv("\xEF\xBB\xBFx,y\n0,0\n1,0\n1,1\n", "bom.csv", "m");
  ASSERT_EQ(csv.polylines.size(), 1u);
  EXPECT_EQ(csv.polylines[0].points.size(), 3u);
  const PolylineCsv keyed =
      parse_polyline_csv("\xEF\xBB\xBFpolyline,x,y\nA,0,0\nA,1,0\nA,1,1\n", "bom.csv", "m");
  EXPECT_TRUE(keyed.keyed);
}

TEST(PolylineCsv, ImplausibleCoordinatesAndBulgesAreRefused) {
  // 1e300 m became a navmesh; 2e5 mm is fine (200 m), 2e8 mm (200 km) is not.
  expect_error("0,0\n1e300,0\n1,1\n", "walls.csv:2: polyline 1 x: 1e+300 m is outside");
  expect_error("0,0\n0,2e8\n1,1\n", "polyline 1 y", "mm");
  EXPECT_NO_THROW(parse_polyline_csv("0,0\n0,2e5\n1,1\n", "walls.csv", "mm"));
  // A bulge of 1e20 became a straight edge, 1e6 a 2000 km circle; 100 (357.7 deg) is the bound.
  expect_error("polyline,x,y,bulge\nA,0,0,1e20\nA,1,0,0\nA,1,1,0\n", "walls.csv:2: field 'bulge'");
  expect_error("polyline,x,y,bulge\nA,0,0,0\nA,1,0,-1e6\nA,1,1,0\n", "walls.csv:3");
  EXPECT_NO_THROW(
      parse_polyline_csv("polyline,x,y,bulge\nA,0,0,1\nA,1,0,-100\n", "walls.csv", "m"));
}

}  // namespace
}  // namespace floorcast::maptools

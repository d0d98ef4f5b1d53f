#include "floorcast/maptools/plan_grid.hpp"

#include <gtest/gtest.h>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "floorcast/core/error.hpp"
#include "floorcast/core/file_io.hpp"
#include "floorcast/testing/testing.hpp"
#include "plan_grid/steps.hpp"

namespace floorcast::maptools {
namespace {

using floorcast::testing::TempDir;

// A print: white paper, black 1 px strokes (anti-aliased where asked).
struct Print {
  cv::Mat img;
  Print(int w, int h) : img(h, w, CV_8UC1, cv::Scalar(255)) {}
  void line(int x0, int y0, int x1, int y1, bool aa = false) {
    cv::line(img, {x0, y0}, {x1, y1}, cv::Scalar(0), 1, aa ? cv::LINE_AA : cv::LINE_8);
  }
  void rect(int x0, int y0, int x1, int y1) {
    line(x0, y0, x1, y0), line(x1, y0, x1, y1), line(x1, y1, x0, y1), line(x0, y1, x0, y0);
  }
  std::filesystem::path save(const TempDir& dir, const std::string& name = "plan.png") const {
    const auto p = dir / name;
    EXPECT_TRUE(cv::imwrite(p.string(), img));
    return p;
  }
};

PlanGridOptions cm_options() {
  PlanGridOptions o;
  o.pixel_size_m = 0.01;
  o.resolution_m = 0.01;
  return o;
}

// Image pixel (x, y) of a print cropped at (cx, cy) -> grid cell at 1 px per cell.
core::CellIndex cell_of_pixel(const artifacts::OccupancyGrid& g, int x, int y, int cx, int cy) {
  return {g.geometry().rows() - 1 - (y - cy), x - cx};
}

TEST(PlanGrid, CropAndOriginExactToThePixel) {
  TempDir dir;
  Print p(400, 300);
  p.rect(50, 30, 249, 179);  // 200 x 150 px drawing inside uncropped margins
  PlanGridOptions o = cm_options();
  o.origin_m = {2.0, 3.0};
  o.seeds = {{3.0, 3.75}};
  const PlanGridResult r = build_plan_grid(p.save(dir), o);
  ASSERT_FALSE(r.leak);
  EXPECT_EQ(r.crop_x, 50);
  EXPECT_EQ(r.crop_y, 30);
  EXPECT_EQ(r.grid.geometry().cols(), 200);
  EXPECT_EQ(r.grid.geometry().rows(), 150);
  EXPECT_EQ(r.grid.geometry().origin_m(), (core::Vec2{2.0, 3.0}));
  // The bottom-left ink pixel is cell (0, 0), whose lower-left corner is the origin.
  EXPECT_EQ(r.grid.at({0, 0}), artifacts::Cell::Occupied);
  EXPECT_EQ(r.grid.at({1, 1}), artifacts::Cell::Free);
  EXPECT_EQ(r.grid.at({149, 199}), artifacts::Cell::Occupied);
  EXPECT_EQ(r.grid.at({148, 198}), artifacts::Cell::Free);
  // Without cropping the origin is the image's lower-left corner.
  o.crop = false;
  o.origin_m = {};
  o.seeds = {{1.0, 2.0}};
  const PlanGridResult u = build_plan_grid(p.save(dir), o);
  EXPECT_EQ(u.grid.geometry().cols(), 400);
  EXPECT_EQ(u.grid.at({300 - 1 - 179, 50}), artifacts::Cell::Occupied);
  EXPECT_EQ(u.grid.at({300 - 1 - 178, 51}), artifacts::Cell::Free);
}

TEST(PlanGrid, DoubleOutlinesFilledAndOutsideOccupied) {
  TempDir dir;
  Print p(300, 200);
  p.rect(10, 10, 289, 189);  // outer face of the wall
  p.rect(25, 25, 274, 174);  // inner face: a 15 px thick wall drawn as two outlines
  PlanGridOptions o = cm_options();
  o.seeds = {{1.5, 1.0}};
  const PlanGridResult r = build_plan_grid(p.save(dir), o);
  ASSERT_FALSE(r.leak);
  const artifacts::OccupancyGrid& g = r.grid;
  EXPECT_EQ(g.at(cell_of_pixel(g, 18, 100, 10, 10)),
            artifacts::Cell::Occupied);  // between the outlines
  EXPECT_EQ(g.at(cell_of_pixel(g, 150, 17, 10, 10)), artifacts::Cell::Occupied);
  EXPECT_EQ(g.at(cell_of_pixel(g, 26, 100, 10, 10)),
            artifacts::Cell::Free);  // just inside the inner face
  EXPECT_EQ(g.at(cell_of_pixel(g, 150, 100, 10, 10)), artifacts::Cell::Free);
  // Free = the inner face's interior exactly: 248 x 148 px.
  EXPECT_EQ(g.count(artifacts::Cell::Free), 248u * 148u);
}

TEST(PlanGrid, SmallCornerGapClosedDoorwayKeptOpen) {
  TempDir dir;
  Print p(600, 300);
  // Outline with a 3 px gap at the top-left corner: the top edge starts 3 px right of it.
  p.line(3 + 10, 10, 589, 10);
  p.line(589, 10, 589, 289);
  p.line(589, 289, 10, 289);
  p.line(10, 289, 10, 10);
  // An inner wall at x = 300 with a 1 m (100 px) doorway.
  p.line(300, 10, 300, 100);
  p.line(300, 201, 300, 289);
  PlanGridOptions o = cm_options();
  o.resolution_m = 0.05;
  o.seeds = {{1.0, 1.0}};  // left room only
  const PlanGridResult r = build_plan_grid(p.save(dir), o);
  ASSERT_FALSE(r.leak) << "the 3 px corner gap leaked";
  const core::GridGeometry& g = r.grid.geometry();
  // The right room is reached through the doorway.
  EXPECT_EQ(r.grid.at(*g.cell_containing({4.5, 1.5})), artifacts::Cell::Free);
  // The doorway itself is free.
  EXPECT_EQ(r.grid.at(*g.cell_containing({2.9, 1.4})), artifacts::Cell::Free);
  EXPECT_EQ(r.grid.at(*g.cell_containing({2.9, 1.4})), artifacts::Cell::Free);
  // The corner cell with the gap stays an obstacle, like the wall.
  EXPECT_EQ(r.grid.at({g.rows() - 1, 0}), artifacts::Cell::Occupied);
}

TEST(PlanGrid, LeakIsReportedWithLocationAndWidth) {
  TempDir dir;
  Print p(500, 300);
  // A 60 cm opening in the bottom wall, from x = 200 to x = 260.
  p.line(10, 10, 489, 10);
  p.line(489, 10, 489, 289);
  p.line(489, 289, 260, 289);
  p.line(200, 289, 10, 289);
  p.line(10, 289, 10, 10);
  PlanGridOptions o = cm_options();
  o.resolution_m = 0.05;
  o.seeds = {{2.0, 1.5}};
  const PlanGridResult r = build_plan_grid(p.save(dir), o);
  ASSERT_TRUE(r.leak);
  // The crop starts at image column 10 and its bottom row is the wall at image row 289 (y = 0):
  // the opening's centre, image column 230, is x = 2.2 m.
  EXPECT_NEAR(r.leak->location_m.x, 2.20, 0.1);
  EXPECT_NEAR(r.leak->location_m.y, 0.0, 0.1);
  EXPECT_NEAR(r.leak->width_m, 0.60, 0.1);
  EXPECT_NEAR(r.leak->edge_m.y, 0.0, 0.02);
  EXPECT_NEAR(r.leak->edge_m.x, 2.2, 0.3);
  // A boundary ring closing the outline stops it.
  o.boundary = artifacts::Ring{{0.0, 0.0}, {4.8, 0.0}, {4.8, 2.8}, {0.0, 2.8}};
  const PlanGridResult closed = build_plan_grid(p.save(dir), o);
  EXPECT_FALSE(closed.leak);
  EXPECT_EQ(closed.grid.at(*closed.grid.geometry().cell_containing({2.2, 0.02})),
            artifacts::Cell::Occupied);
  EXPECT_EQ(closed.grid.at(*closed.grid.geometry().cell_containing({2.2, 0.2})),
            artifacts::Cell::Free);
}

TEST(PlanGrid, AntiAliasedStrokesSpecksAndPillars) {
  TempDir dir;
  Print p(400, 300);
  p.line(10, 10, 389, 15, true);
  p.line(389, 15, 385, 289, true);
  p.line(385, 289, 10, 289, true);
  p.line(10, 289, 10, 10, true);
  cv::rectangle(p.img, cv::Rect(100, 100, 2, 2), cv::Scalar(0), cv::FILLED);    // speck
  cv::rectangle(p.img, cv::Rect(200, 100, 20, 20), cv::Scalar(0), cv::FILLED);  // pillar
  PlanGridOptions o = cm_options();
  o.seeds = {{1.0, 1.0}};
  const PlanGridResult r = build_plan_grid(p.save(dir), o);
  ASSERT_FALSE(r.leak);
  EXPECT_GE(r.specks_removed, 1);
  EXPECT_EQ(r.grid.at(cell_of_pixel(r.grid, 100, 100, 10, 10)), artifacts::Cell::Free);
  EXPECT_EQ(r.grid.at(cell_of_pixel(r.grid, 210, 110, 10, 10)), artifacts::Cell::Occupied);
}

TEST(PlanGrid, ResampleMatchesAnyPixelReference) {
  TempDir dir;
  Print p(337, 211);
  p.rect(0, 0, 336, 210);
  p.line(150, 0, 150, 120);
  p.line(151, 60, 300, 61, true);
  const auto path = p.save(dir);
  PlanGridOptions o = cm_options();
  o.seeds = {{0.5, 0.5}};
  const artifacts::OccupancyGrid fine = build_plan_grid(path, o).grid;
  for (double res : {0.05, 0.03, 0.025, 0.07}) {
    o.resolution_m = res;
    const artifacts::OccupancyGrid coarse = build_plan_grid(path, o).grid;
    const core::GridGeometry& g = coarse.geometry();
    EXPECT_EQ(g.cols(), int(std::ceil(337 * 0.01 / res - 1e-9)));
    // Reference: a coarse cell is free iff every fine cell overlapping it (with area) exists
    // and is free.
    for (int r = 0; r < g.rows(); ++r)
      for (int c = 0; c < g.cols(); ++c) {
        bool all_free = true;
        for (int fr = 0; fr < fine.geometry().rows(); ++fr)
          for (int fc = 0; fc < fine.geometry().cols(); ++fc) {
            const double x0 = fc * 0.01, y0 = fr * 0.01;
            const bool overlaps = x0 < (c + 1) * res - 1e-9 && x0 + 0.01 > c * res + 1e-9 &&
                                  y0 < (r + 1) * res - 1e-9 && y0 + 0.01 > r * res + 1e-9;
            if (overlaps && fine.at({fr, fc}) != artifacts::Cell::Free) all_free = false;
          }
        if ((c + 1) * res > 3.37 + 1e-9 || (r + 1) * res > 2.11 + 1e-9) all_free = false;
        ASSERT_EQ(coarse.at({r, c}) == artifacts::Cell::Free, all_free)
            << "res " << res << " cell " << r << "," << c;
      }
  }
}

TEST(PlanGrid, LargestEnclosedRegionWithoutSeeds) {
  TempDir dir;
  Print p(300, 200);
  p.rect(0, 0, 299, 199);
  p.line(100, 0, 100, 199);  // a small room (left) and a large one (right)
  const PlanGridResult r = build_plan_grid(p.save(dir), cm_options());
  ASSERT_FALSE(r.leak);
  EXPECT_EQ(r.grid.at({100, 50}), artifacts::Cell::Occupied);
  EXPECT_EQ(r.grid.at({100, 200}), artifacts::Cell::Free);
  ASSERT_EQ(r.seeds_m.size(), 1u);
  EXPECT_GT(r.seeds_m[0].x, 1.0);
}

// A 1-bit monochrome BMP, the appendices' final format (written by hand: OpenCV writes none).
std::string one_bit_bmp(const cv::Mat& bw) {
  const int w = bw.cols, h = bw.rows, stride = ((w + 31) / 32) * 4;
  const int data = 14 + 40 + 8, size = data + stride * h;
  std::string b(std::size_t(size), '\0');
  auto put32 = [&](int at, std::uint32_t v) {
    for (int k = 0; k < 4; ++k) b[std::size_t(at + k)] = char((v >> (8 * k)) & 0xff);
  };
  b[0] = 'B', b[1] = 'M';
  put32(2, std::uint32_t(size));
  put32(10, std::uint32_t(data));
  put32(14, 40);
  put32(18, std::uint32_t(w));
  put32(22, std::uint32_t(h));
  b[26] = 1, b[28] = 1;
  put32(34, std::uint32_t(stride * h));
  put32(54, 0x000000);  // palette 0: black
  put32(58, 0xffffff);  // palette 1: white
  for (int r = 0; r < h; ++r)
    for (int c = 0; c < w; ++c)
      if (bw.at<std::uint8_t>(h - 1 - r, c))  // bottom-up rows
        b[std::size_t(data + r * stride + c / 8)] |= char(0x80 >> (c % 8));
  return b;
}

// An 8-bit palette BMP: index 0 white paper, index 1 cyan ink (luminance 70 %, red 0).
std::string palette_bmp(const cv::Mat& bw) {
  const int w = bw.cols, h = bw.rows, stride = ((w + 3) / 4) * 4;
  const int data = 14 + 40 + 256 * 4, size = data + stride * h;
  std::string b(std::size_t(size), '\0');
  auto put32 = [&](int at, std::uint32_t v) {
    for (int k = 0; k < 4; ++k) b[std::size_t(at + k)] = char((v >> (8 * k)) & 0xff);
  };
  b[0] = 'B', b[1] = 'M';
  put32(2, std::uint32_t(size));
  put32(10, std::uint32_t(data));
  put32(14, 40);
  put32(18, std::uint32_t(w));
  put32(22, std::uint32_t(h));
  b[26] = 1, b[28] = 8;
  put32(34, std::uint32_t(stride * h));
  put32(54, 0xffffff);  // white
  put32(58, 0x00ffff);  // B G R order in the file: cyan = (255, 255, 0)
  for (int k = 2; k < 256; ++k) put32(54 + 4 * k, 0xffffff);
  for (int r = 0; r < h; ++r)
    for (int c = 0; c < w; ++c)
      b[std::size_t(data + r * stride + c)] = bw.at<std::uint8_t>(h - 1 - r, c) ? 0 : 1;
  return b;
}

TEST(PlanGrid, DecodesOneBitBmpRgbaAnd16Bit) {
  TempDir dir;
  Print p(120, 80);
  p.rect(5, 5, 114, 74);
  PlanGridOptions o = cm_options();
  o.seeds = {{0.5, 0.3}};
  const artifacts::OccupancyGrid reference = build_plan_grid(p.save(dir), o).grid;

  floorcast::testing::write_text(dir / "plan.bmp", one_bit_bmp(p.img));
  const cv::Mat dark = plan_grid::read_darkness(dir / "plan.bmp").mat;
  EXPECT_EQ(dark.at<std::uint8_t>(5, 50), 255);
  EXPECT_EQ(dark.at<std::uint8_t>(40, 50), 0);
  EXPECT_EQ(build_plan_grid(dir / "plan.bmp", o).grid, reference);

  // RGBA: transparent *black* background (what CAD exports often hold) is paper.
  cv::Mat rgba(p.img.size(), CV_8UC4, cv::Scalar(0, 0, 0, 0));
  rgba.setTo(cv::Scalar(0, 0, 0, 255), p.img == 0);
  ASSERT_TRUE(cv::imwrite((dir / "rgba.png").string(), rgba));
  EXPECT_EQ(build_plan_grid(dir / "rgba.png", o).grid, reference);

  cv::Mat g16;
  p.img.convertTo(g16, CV_16U, 257.0);
  ASSERT_TRUE(cv::imwrite((dir / "g16.png").string(), g16));
  EXPECT_EQ(build_plan_grid(dir / "g16.png", o).grid, reference);

  // A palette print with coloured strokes: cyan is ink.
  floorcast::testing::write_text(dir / "palette.bmp", palette_bmp(p.img));
  EXPECT_EQ(build_plan_grid(dir / "palette.bmp", o).grid, reference);

  ASSERT_TRUE(cv::imwrite((dir / "plan.pgm").string(), p.img));
  EXPECT_EQ(build_plan_grid(dir / "plan.pgm", o).grid, reference);
}

TEST(PlanGrid, BadInputIsRefusedNamingFileAndPoint) {
  TempDir dir;
  Print p(120, 80);
  p.rect(5, 5, 114, 74);
  const auto path = p.save(dir);
  PlanGridOptions o = cm_options();
  auto expect_error = [&](const std::filesystem::path& file, const PlanGridOptions& opt,
                          const std::string& needle) {
    try {
      build_plan_grid(file, opt);
      ADD_FAILURE() << "no error, expected " << needle;
    } catch (const core::Error& e) {
      EXPECT_NE(std::string(e.what()).find(needle), std::string::npos) << e.what();
    }
  };
  o.seeds = {{0.05, 0.3}};  // on the left wall (x = 0 .. 0.01)
  o.seeds = {{0.005, 0.3}};
  expect_error(path, o, "inside a wall");
  o.seeds = {{5.0, 0.3}};
  expect_error(path, o, "outside the drawing");
  o.seeds = {};
  Print blank(50, 50);
  expect_error(blank.save(dir, "blank.png"), o, "no drawing");
  const std::string bytes = floorcast::core::read_file(path);
  floorcast::testing::write_text(dir / "trunc.png", bytes.substr(0, bytes.size() / 2));
  expect_error(dir / "trunc.png", o, "trunc.png");
  floorcast::testing::write_text(dir / "huge.pgm", "P5\n100000 100000\n255\n");
  expect_error(dir / "huge.pgm", o, "100000 x 100000");
  floorcast::testing::write_text(dir / "zero.pgm", "P5\n0 0\n255\n");
  expect_error(dir / "zero.pgm", o, "zero.pgm");
  o.resolution_m = 0.005;
  expect_error(path, o, "finer");
}

TEST(PlanGrid, OuterOpeningsClosedInteriorDoorwaysKept) {
  TempDir dir;
  cv::Mat img(320, 620, CV_8UC1, cv::Scalar(255));
  auto line = [&](int x0, int y0, int x1, int y1) {
    cv::line(img, {x0, y0}, {x1, y1}, cv::Scalar(0), 1);
  };
  // 6 x 3 m outline (image x 10..609, y 10..309) with a 0.8 m opening in the bottom wall at
  // x = 100..180 and a 1 m interior doorway in the wall at x = 310 (y = 110..210).
  line(10, 10, 609, 10);
  line(609, 10, 609, 309);
  line(609, 309, 180, 309);
  line(100, 309, 10, 309);
  line(10, 309, 10, 10);
  line(310, 10, 310, 110);
  line(310, 210, 310, 309);
  const auto path = dir / "open.png";
  ASSERT_TRUE(cv::imwrite(path.string(), img));
  PlanGridOptions o;
  o.pixel_size_m = 0.01;
  o.resolution_m = 0.05;
  o.seeds = {{1.0, 1.5}};
  ASSERT_TRUE(build_plan_grid(path, o).leak);
  o.close_openings_m = 0.5;  // narrower than the opening: still a leak
  ASSERT_TRUE(build_plan_grid(path, o).leak);
  o.close_openings_m = 1.2;
  const PlanGridResult r = build_plan_grid(path, o);
  ASSERT_FALSE(r.leak);
  ASSERT_EQ(r.closed_openings.size(), 1u);
  // The opening's centre: image x 140 -> map x 1.30, on the bottom wall (y = 0).
  EXPECT_NEAR(r.closed_openings[0].centre_m.x, 1.30, 0.1);
  EXPECT_NEAR(r.closed_openings[0].centre_m.y, 0.0, 0.15);
  EXPECT_NEAR(r.closed_openings[0].width_m, 0.8, 0.3);
  const core::GridGeometry& g = r.grid.geometry();
  // The interior doorway stays open: the right room is free.
  EXPECT_EQ(r.grid.at(*g.cell_containing({4.5, 1.5})), artifacts::Cell::Free);
  EXPECT_EQ(r.grid.at(*g.cell_containing({3.0, 1.5})), artifacts::Cell::Free);
  // The closure bulges at most a few centimetres into the room (R = 0.6 m, w = 0.8 m:
  // 0.6 - sqrt(0.36 - 0.16) = 0.15 m past the wall line at its middle).
  EXPECT_EQ(r.grid.at(*g.cell_containing({1.3, 0.3})), artifacts::Cell::Free);
  EXPECT_EQ(r.grid.at(*g.cell_containing({0.5, 0.1})), artifacts::Cell::Free);
  // Rooms along the outer walls keep their size: same cells as with a boundary ring.
  PlanGridOptions b = o;
  b.close_openings_m = 0;
  b.boundary = artifacts::Ring{{0.0, 0.0}, {6.0, 0.0}, {6.0, 3.0}, {0.0, 3.0}};
  const PlanGridResult ring = build_plan_grid(path, b);
  ASSERT_FALSE(ring.leak);
  std::size_t differ = 0;
  for (std::size_t i = 0; i < ring.grid.cells().size(); ++i)
    differ += ring.grid.cells()[i] != r.grid.cells()[i];
  // Only the arc's cap differs: a circular segment over the 0.8 m opening, about
  // (2/3) * 0.8 m * 0.15 m = 0.08 m^2 = 32 cells of 5 cm (plus a block of rounding).
  EXPECT_LE(differ, 40u) << "cells differing from the boundary-ring result";
  EXPECT_GT(differ, 0u);
}

}  // namespace
}  // namespace floorcast::maptools

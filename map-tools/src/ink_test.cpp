// Coloured prints: ink parsing, the pixel assignment, and the campus generator's architect's
// prints (walls, doors, furniture, labels, dimensions in their own colours) against the clean
// prints: --ink and --ink auto must give the clean print's grid (IoU >= 0.98).
#include "floorcast/maptools/ink.hpp"

#include <gtest/gtest.h>

#include <chrono>
#include <iostream>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "architect.hpp"
#include "exports.hpp"
#include "floorcast/core/error.hpp"
#include "floorcast/maptools/plan_grid.hpp"
#include "floorcast/testing/testing.hpp"
#include "ink_image.hpp"

namespace floorcast::maptools {
namespace {

using floorcast::testing::TempDir;

TEST(InkList, ParsesAndRefuses) {
  const auto l = core::parse_ink_list("#00ff00, ff0000", "--ink");
  ASSERT_EQ(l.size(), 2u);
  EXPECT_EQ(l[0], (InkColour{0, 255, 0}));
  EXPECT_EQ(l[1].hex(), "#ff0000");
  for (const char* bad : {"", "#00ff0", "#00ff00,", "#gg0000", "#ffffff", "#000000,#000000"})
    EXPECT_THROW(core::parse_ink_list(bad, "--ink"), core::Error) << bad;
}

// Two inks drawn anti-aliased (OpenCV LINE_AA blends towards the colour over white).
cv::Mat two_ink_print() {
  cv::Mat img(200, 300, CV_8UC3, cv::Scalar(255, 255, 255));
  cv::line(img, {20, 30}, {280, 170}, cv::Scalar(0, 160, 0), 3, cv::LINE_AA);  // green
  cv::circle(img, {150, 100}, 60, cv::Scalar(0, 0, 220), 2, cv::LINE_AA);      // red
  return img;
}

TEST(Ink, ClustersAntiAliasedStrokesBackToTheirInks) {
  const std::vector<InkColour> inks = ink::cluster_inks(two_ink_print(), 48);
  std::string found;
  for (const InkColour& k : inks) found += k.hex() + " ";
  ASSERT_EQ(inks.size(), 2u) << found;
  auto near = [&](InkColour want) {
    for (const InkColour& k : inks)
      if (std::abs(k.r - want.r) + std::abs(k.g - want.g) + std::abs(k.b - want.b) <= 12)
        return true;
    return false;
  };
  EXPECT_TRUE(near({0, 160, 0}));
  EXPECT_TRUE(near({220, 0, 0}));
}

TEST(Ink, DarknessCountsOnlyTheSelectedInk) {
  const cv::Mat img = two_ink_print();
  const std::vector<InkColour> green{{0, 160, 0}}, red{{220, 0, 0}};
  const cv::Mat d = ink::ink_darkness(img, green, red, 48);
  EXPECT_EQ(d.at<std::uint8_t>(30 + 0, 20 + 0), 255);  // on the green line's start
  EXPECT_EQ(d.at<std::uint8_t>(100, 90), 0);           // on the red circle (x = 150 - 60)
  // A half-covered edge pixel of the green line has about half the darkness.
  cv::Mat g;
  cv::inRange(d, 60, 200, g);
  EXPECT_GT(cv::countNonZero(g), 100);
}

double free_iou(const artifacts::OccupancyGrid& a, const artifacts::OccupancyGrid& b) {
  EXPECT_EQ(a.geometry().rows(), b.geometry().rows());
  EXPECT_EQ(a.geometry().cols(), b.geometry().cols());
  long inter = 0, uni = 0;
  for (int r = 0; r < std::min(a.geometry().rows(), b.geometry().rows()); ++r)
    for (int c = 0; c < std::min(a.geometry().cols(), b.geometry().cols()); ++c) {
      const bool fa = a.at({r, c}) == artifacts::Cell::Free;
      const bool fb = b.at({r, c}) == artifacts::Cell::Free;
      inter += fa && fb;
      uni += fa || fb;
    }
  return uni ? double(inter) / double(uni) : 0;
}

void save(const std::filesystem::path& p, const cv::Mat& img) {
  ASSERT_TRUE(cv::imwrite(p.string(), img)) << p;
}

// Modules 3, 1 and 11 have the three wall colours (near-black, blue, brown: id % 3); 3 is the
// cafeteria (round tables drawn as walls, furniture between them), 1 the office wing (doors),
// 11 the research offices.
TEST(ArchitectPrints, InkAndInkAutoRecoverTheCleanGrid) {
  const campus::CampusDesign c = campus::make_campus();
  TempDir dir;
  for (int id : {3, 1, 11}) {
    const campus::ModuleDesign& m = c.modules[std::size_t(id)];
    const campus::RectilinearPlan plan = campus::plan_of(m);
    campus::Rng rng(2026 * 1000003ULL + std::uint64_t(id)), arch_rng(7 + std::uint64_t(id));
    const cv::Mat clean = campus::render_print(m, plan, rng);
    const cv::Mat arch = campus::render_architect_print(m, plan, clean, arch_rng);
    const auto clean_png = dir / ("clean" + std::to_string(id) + ".png");
    const auto arch_png = dir / ("arch" + std::to_string(id) + ".png");
    save(clean_png, clean);
    save(arch_png, arch);

    PlanGridOptions o;
    o.pixel_size_m = 0.01;
    o.resolution_m = 0.05;
    for (core::Vec2 s : m.seeds) o.seeds.push_back(campus::to_map(s));
    // The module's boundary.csv: the outline's outer face (the doors to the neighbours cross it).
    o.boundary =
        artifacts::Ring{campus::to_map({0, 0}), campus::to_map({m.width_m, 0}),
                        campus::to_map({m.width_m, m.height_m}), campus::to_map({0, m.height_m})};
    const PlanGridResult want = build_plan_grid(clean_png, o);
    ASSERT_FALSE(want.leak);

    const campus::ArchPalette pal = campus::arch_palette(m);
    const campus::InkRgb w = pal[campus::ArchLayer::Walls];
    PlanGridOptions oi = o;
    oi.ink.colours = {{w.r, w.g, w.b}};
    const auto t0 = std::chrono::steady_clock::now();
    const PlanGridResult got = build_plan_grid(arch_png, oi);
    const double secs =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    ASSERT_FALSE(got.leak) << "module " << id;
    EXPECT_EQ(got.crop_x, want.crop_x);
    EXPECT_EQ(got.crop_y, want.crop_y);
    const double iou = free_iou(want.grid, got.grid);
    EXPECT_GE(iou, 0.98) << "module " << id;

    PlanGridOptions oa = o;
    oa.ink.automatic = true;
    const PlanGridResult autop = build_plan_grid(arch_png, oa);
    ASSERT_EQ(autop.inks_used.size(), 1u);
    EXPECT_LE(std::abs(autop.inks_used[0].r - w.r) + std::abs(autop.inks_used[0].g - w.g) +
                  std::abs(autop.inks_used[0].b - w.b),
              24)
        << "module " << id << ": auto chose " << autop.inks_used[0].hex() << ", walls are "
        << w.hex();
    const double iou_auto = free_iou(want.grid, autop.grid);
    EXPECT_GE(iou_auto, 0.98) << "module " << id;
    std::cout << "module " << id << " (" << m.name << "): IoU --ink " << iou << ", --ink auto "
              << iou_auto << ", " << arch.cols << "x" << arch.rows << " px, --ink " << secs
              << " s\n";
  }
}

// Doors drawn in the wall colour (campus-gen --wall-colour-doors): with the wall ink alone, leaf
// and arc close every room off; --open-doors finds and erases them, and the grid is the clean
// print's again, the rooms joined to the corridor. On the clean print the option changes nothing.
// Module 1 is the office wing (single and double doors), 11 the research offices.
TEST(ArchitectPrints, OpenDoorsConnectsRoomsBehindWallColouredDoors) {
  const campus::CampusDesign c = campus::make_campus();
  TempDir dir;
  for (int id : {1, 11}) {
    const campus::ModuleDesign& m = c.modules[std::size_t(id)];
    const campus::RectilinearPlan plan = campus::plan_of(m);
    campus::Rng rng(2026 * 1000003ULL + std::uint64_t(id)), arch_rng(7 + std::uint64_t(id));
    const cv::Mat clean = campus::render_print(m, plan, rng);
    const cv::Mat arch = campus::render_architect_print(m, plan, clean, arch_rng, true);
    const auto clean_png = dir / ("clean" + std::to_string(id) + ".png");
    const auto arch_png = dir / ("doors" + std::to_string(id) + ".png");
    save(clean_png, clean);
    save(arch_png, arch);

    PlanGridOptions o;
    o.pixel_size_m = 0.01;
    o.resolution_m = 0.05;
    for (core::Vec2 s : m.seeds) o.seeds.push_back(campus::to_map(s));
    o.boundary =
        artifacts::Ring{campus::to_map({0, 0}), campus::to_map({m.width_m, 0}),
                        campus::to_map({m.width_m, m.height_m}), campus::to_map({0, m.height_m})};
    o.fill_radius_m = 0.17;  // rooms that are closed off are filled, and reported
    const PlanGridResult want = build_plan_grid(clean_png, o);
    ASSERT_FALSE(want.leak);

    // The clean print has no door symbols: the option leaves it as it is.
    PlanGridOptions od = o;
    od.open_doors = true;
    const PlanGridResult same = build_plan_grid(clean_png, od);
    EXPECT_EQ(same.doors_opened, 0) << "module " << id;
    EXPECT_TRUE(same.grid == want.grid) << "module " << id;

    const campus::InkRgb w = campus::arch_palette(m)[campus::ArchLayer::Walls];
    PlanGridOptions oi = o;
    oi.ink.colours = {{w.r, w.g, w.b}};
    const PlanGridResult closed = build_plan_grid(arch_png, oi);
    ASSERT_FALSE(closed.leak) << "module " << id;
    // Closed off: the rooms are regions of their own, each cut by a door's quarter disc.
    EXPECT_GE(closed.disconnected.size(), want.disconnected.size() + 5) << "module " << id;
    oi.fill_radius_m = 0;
    const double iou_closed = free_iou(want.grid, build_plan_grid(arch_png, oi).grid);
    EXPECT_LT(iou_closed, 0.9) << "module " << id;

    oi.fill_radius_m = o.fill_radius_m;
    oi.open_doors = true;
    const auto t0 = std::chrono::steady_clock::now();
    const PlanGridResult open = build_plan_grid(arch_png, oi);
    const double secs =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    ASSERT_FALSE(open.leak) << "module " << id;
    EXPECT_GT(open.doors_opened, 0);
    EXPECT_EQ(open.disconnected.size(), want.disconnected.size()) << "module " << id;
    const double iou = free_iou(want.grid, open.grid);
    EXPECT_GE(iou, 0.98) << "module " << id;
    std::cout << "module " << id << " (" << m.name << "): " << open.doors_opened
              << " doors opened; IoU without --open-doors " << iou_closed << " ("
              << closed.disconnected.size() << " regions apart), with it " << iou << " ("
              << open.disconnected.size() << " apart, clean print " << want.disconnected.size()
              << "), " << secs << " s\n";
  }
}

// The layers' guesses on an architect's print: every layer found, each guessed right.
TEST(ArchitectPrints, LayersAreFoundAndGuessed) {
  const campus::CampusDesign c = campus::make_campus();
  TempDir dir;
  for (int id : {6}) {
    const campus::ModuleDesign& m = c.modules[std::size_t(id)];
    const campus::RectilinearPlan plan = campus::plan_of(m);
    campus::Rng rng(1), arch_rng(2);
    const cv::Mat clean = campus::render_print(m, plan, rng);
    const cv::Mat arch = campus::render_architect_print(m, plan, clean, arch_rng);
    const auto png = dir / "arch.png";
    save(png, arch);
    std::string sheet;
    const PrintLayers pl = analyse_print_layers(png, 0.01, 48, &sheet);
    EXPECT_GT(sheet.size(), 1000u);
    const campus::ArchPalette pal = campus::arch_palette(m);
    for (int l = 0; l < campus::kArchLayers; ++l) {
      const campus::InkRgb k = pal.ink[std::size_t(l)];
      const InkLayer* found = nullptr;
      for (const InkLayer& x : pl.layers)
        if (std::abs(x.colour.r - k.r) + std::abs(x.colour.g - k.g) + std::abs(x.colour.b - k.b) <=
            24)
          found = &x;
      ASSERT_NE(found, nullptr) << "module " << id << ": no ink near " << k.hex() << " ("
                                << campus::layer_name(campus::ArchLayer(l)) << ")";
      EXPECT_EQ(std::string(to_string(found->guess)), campus::layer_name(campus::ArchLayer(l)))
          << "module " << id << " " << k.hex() << ": " << found->reason();
      std::cout << "module " << id << " " << found->colour.hex() << " " << to_string(found->guess)
                << " " << 100 * found->share << " %: " << found->reason() << "\n";
    }
  }
}

}  // namespace
}  // namespace floorcast::maptools

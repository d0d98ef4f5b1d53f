#include "floorcast/artifacts/ray_table_view.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <vector>

#include "floorcast/core/error.hpp"

namespace floorcast::artifacts {
namespace {

constexpr double kPi = std::numbers::pi;

// A 3 x 4 grid at 0.5 m from (-1, 2), 8 bins; value = 100 * cell + k; cell 5 not cast.
struct Small {
  core::GridGeometry g{3, 4, 0.5, {-1.0, 2.0}};
  std::vector<std::uint16_t> ranges;
  std::vector<std::uint8_t> mask;
  Small() : mask(12, 1) {
    for (std::size_t c = 0; c < 12; ++c)
      for (int k = 0; k < 8; ++k) ranges.push_back(std::uint16_t(100 * c + std::size_t(k)));
    mask[5] = 0;
  }
  RayTableView view() const {
    return {g, core::AngleBins(8), 0.001, 1.0, ranges.data(), mask.data()};
  }
};

TEST(RayTableView, CellRunsAreContiguous) {
  const Small s;
  const RayTableView v = s.view();
  EXPECT_TRUE(v.is_u16());
  EXPECT_EQ(v.u8_cell(3), nullptr);
  EXPECT_EQ(v.cell_run<std::uint16_t>(3), s.ranges.data() + 3 * 8);
  EXPECT_EQ(v.raw(7, 6), 706u);
  EXPECT_DOUBLE_EQ(v.range_m(7, 6), 0.706);
  EXPECT_DOUBLE_EQ(v.range_m(core::CellIndex{1, 3}, 2), 0.702);
  EXPECT_FALSE(v.was_cast(5));
  EXPECT_TRUE(v.was_cast(6));
}

TEST(RayTableView, CellOfAgreesWithTheGeometryOnEdgesAndRefusesOutside) {
  const Small s;
  const RayTableView v = s.view();
  for (const core::Vec2 p : {core::Vec2{-1.0, 2.0}, core::Vec2{-0.5, 2.5}, core::Vec2{0.49, 3.0},
                             core::Vec2{0.999, 3.499}, core::Vec2{0.0, 2.0}}) {
    const auto c = s.g.cell_containing(p);
    ASSERT_TRUE(c) << p.x << "," << p.y;
    EXPECT_EQ(v.cell_of(p), std::ptrdiff_t(s.g.linear(*c))) << p.x << "," << p.y;
  }
  for (const core::Vec2 p :
       {core::Vec2{-1.001, 2.1}, core::Vec2{1.0, 2.1}, core::Vec2{0, 3.5}, core::Vec2{0, 1.99}})
    EXPECT_EQ(v.cell_of(p), -1) << p.x << "," << p.y;
}

TEST(RayTableView, BinsRoundToTheNearestAndWrap) {
  const Small s;
  const RayTableView v = s.view();  // step 45 degrees
  const core::AngleBins bins(8);
  for (double th = -7.0; th < 7.0; th += 0.01) {
    // Away from exact ties, the same bin as core::AngleBins::nearest.
    const double t = th / (kPi / 4);
    if (std::abs(t - std::floor(t) - 0.5) < 1e-9) continue;
    ASSERT_EQ(v.nearest_bin(th), bins.nearest(th)) << th;
  }
  EXPECT_EQ(v.nearest_bin(2 * kPi - 0.1), 0);
  EXPECT_EQ(v.nearest_bin(-kPi / 4), 7);
  // A beam's bin: int(base + bearing in bins) mod count, as the beam model computes it.
  const double base = v.bin_base(kPi / 2);  // bin 2, + 0.5
  EXPECT_DOUBLE_EQ(base, 2.5);
  EXPECT_DOUBLE_EQ(v.bins_of_bearing(-kPi / 4), 7.0);
  EXPECT_EQ((int(base + v.bins_of_bearing(-kPi / 4))) % 8, 1);
}

TEST(RayTableView, AnswersTheRangeSourceQuestion) {
  const Small s;
  const RayTableView v = s.view();
  const core::RangeSource& src = v;
  // Cell 6 is (row 1, col 2), centre (0.25, 2.75); bin 2 is 90 degrees.
  EXPECT_DOUBLE_EQ(src.range_m({0.3, 2.6}, kPi / 2), 0.602);
  // Capped at the max range (1 m): cell 11's values are 1.1 m and more.
  EXPECT_DOUBLE_EQ(src.range_m({0.9, 3.4}, 0.0), 1.0);
  // Not cast (an obstacle) or off the grid: 0.
  EXPECT_EQ(src.range_m({-0.4, 2.6}, 0.0), 0.0);
  EXPECT_EQ(src.range_m({5.0, 2.6}, 0.0), 0.0);
}

TEST(RayTableView, RefusesBadInput) {
  const Small s;
  const core::GridGeometry g = s.g;
  EXPECT_THROW(RayTableView(g, core::AngleBins(8), 0.0, 1.0, s.ranges.data(), s.mask.data()),
               core::Error);
  EXPECT_THROW(RayTableView(g, core::AngleBins(8), 0.001, -1.0, s.ranges.data(), s.mask.data()),
               core::Error);
  EXPECT_THROW(
      RayTableView(g, core::AngleBins(8), 0.001, std::nan(""), s.ranges.data(), s.mask.data()),
      core::Error);
  EXPECT_THROW(RayTableView(g, core::AngleBins(8), 0.001, 1.0, s.ranges.data(), nullptr),
               core::Error);
  const std::uint16_t* none = nullptr;
  EXPECT_THROW(RayTableView(g, core::AngleBins(8), 0.001, 1.0, none, s.mask.data()), core::Error);
}

}  // namespace
}  // namespace floorcast::artifacts

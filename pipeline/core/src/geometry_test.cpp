#include "floorcast/core/geometry.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "floorcast/core/error.hpp"

namespace floorcast::core {
namespace {

TEST(GridGeometry, CellCentresAndEdges) {
  const GridGeometry g(4, 5, 0.05, {1.0, 2.0});
  EXPECT_DOUBLE_EQ(g.width_m(), 0.25);
  EXPECT_DOUBLE_EQ(g.height_m(), 0.2);
  const Vec2 c = g.cell_center({0, 0});
  EXPECT_DOUBLE_EQ(c.x, 1.025);
  EXPECT_DOUBLE_EQ(c.y, 2.025);
  EXPECT_EQ(g.cell_of(c), (CellIndex{0, 0}));
  // Half-open cells: the lower-left corner belongs to the cell, the upper-right edge to the next.
  EXPECT_EQ(g.cell_of({1.0, 2.0}), (CellIndex{0, 0}));
  // Exact edges need exactly representable numbers (0.05 is not): use a 0.25 m grid.
  const GridGeometry q(4, 5, 0.25, {1.0, 2.0});
  EXPECT_EQ(q.cell_of({1.75, 2.5}), (CellIndex{2, 3}));
  EXPECT_EQ(q.cell_of({1.7499999, 2.4999999}), (CellIndex{1, 2}));
  EXPECT_EQ(g.cell_of({0.999999, 1.999999}), (CellIndex{-1, -1}));
  EXPECT_FALSE(g.cell_containing({0.999999, 2.1}).has_value());
  EXPECT_FALSE(g.cell_containing({1.25, 2.1}).has_value());  // right edge is outside
  ASSERT_TRUE(g.cell_containing({1.2499, 2.1999}).has_value());
  EXPECT_EQ(*g.cell_containing({1.2499, 2.1999}), (CellIndex{3, 4}));
}

TEST(GridGeometry, RoundTripsEveryCell) {
  const GridGeometry g(7, 9, 0.1, {-3.0, 0.5});
  for (int r = 0; r < g.rows(); ++r)
    for (int c = 0; c < g.cols(); ++c) {
      const CellIndex i{r, c};
      EXPECT_EQ(g.cell_of(g.cell_center(i)), i);
      EXPECT_EQ(g.cell_at(g.linear(i)), i);
    }
}

TEST(GridGeometry, RejectsBadValues) {
  EXPECT_THROW(GridGeometry(0, 5, 0.05), Error);
  EXPECT_THROW(GridGeometry(5, -1, 0.05), Error);
  EXPECT_THROW(GridGeometry(5, 5, 0.0), Error);
  EXPECT_THROW(GridGeometry(5, 5, std::nan("")), Error);
  EXPECT_THROW(GridGeometry(5, 5, std::numeric_limits<double>::infinity()), Error);
  EXPECT_THROW(GridGeometry(5, 5, 0.05, {std::nan(""), 0}), Error);
  EXPECT_THROW(GridGeometry(GridGeometry::kMaxSide + 1, 1, 0.05), Error);
  EXPECT_THROW(GridGeometry(1'000'000, 1'000'000, 0.05), Error);  // 10^12 cells
  try {
    GridGeometry(5, 5, -1.0);
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("resolution"), std::string::npos);
  }
}

}  // namespace
}  // namespace floorcast::core

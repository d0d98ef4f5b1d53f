#include "floorcast/mcl/free_cell_sampler.hpp"

#include <gtest/gtest.h>

#include <vector>

#include "floorcast/core/error.hpp"
#include "floorcast/mcl/rng.hpp"

namespace floorcast::mcl {
namespace {

struct MaskTable {
  std::vector<std::uint8_t> mask, ranges;
  artifacts::RayTableView view;
  MaskTable(int rows, int cols, std::vector<std::uint8_t> m)
      : mask(std::move(m)),
        ranges(mask.size() * 4, 1),
        view(core::GridGeometry(rows, cols, 0.05), core::AngleBins(4), 0.05, 12.0, ranges.data(),
             mask.data()) {}
};

// The k-th free cell is the list's k-th entry, across block boundaries and in a last, partial
// block: the sampler draws exactly what the list of free cells drew.
TEST(FreeCellSampler, TheKthFreeCellIsTheListsKthEntry) {
  const int rows = 37, cols = 101;  // 3737 cells: three full blocks and a partial one
  std::vector<std::uint8_t> mask(std::size_t(rows * cols));
  Rng rng(3);
  for (auto& m : mask) m = rng.uniform() < 0.3 ? 1 : 0;
  mask[0] = 1;
  mask.back() = 1;
  std::vector<std::size_t> list;
  for (std::size_t i = 0; i < mask.size(); ++i)
    if (mask[i]) list.push_back(i);
  const MaskTable t(rows, cols, mask);
  const FreeCellSampler s(t.view);
  ASSERT_EQ(s.count(), list.size());
  for (std::size_t k = 0; k < list.size(); ++k) ASSERT_EQ(s.cell(k), list[k]) << k;
  EXPECT_THROW(s.cell(list.size()), core::Error);
  // 8 bytes per 1024 cells, not 4 bytes per free cell.
  EXPECT_EQ(s.memory_bytes(), 4 * sizeof(std::uint64_t));
}

TEST(FreeCellSampler, EmptyAndFullMasks) {
  const MaskTable none(10, 10, std::vector<std::uint8_t>(100, 0));
  EXPECT_EQ(FreeCellSampler(none.view).count(), 0u);
  const MaskTable all(40, 40, std::vector<std::uint8_t>(1600, 1));
  const FreeCellSampler s(all.view);
  EXPECT_EQ(s.count(), 1600u);
  EXPECT_EQ(s.cell(1024), 1024u);
  EXPECT_EQ(s.cell(1599), 1599u);
}

}  // namespace
}  // namespace floorcast::mcl

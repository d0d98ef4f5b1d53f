#include "floorcast/lidar/scan_assembler.hpp"

#include <gtest/gtest.h>

namespace floorcast::lidar {
namespace {

TEST(ScanAssembler, ARevolutionIsTheNodesBetweenTwoStartFlags) {
  ScanAssembler a(16);
  EXPECT_FALSE(a.add({false, 1, 100, 4}));  // before the first start flag: dropped
  EXPECT_FALSE(a.add({true, 2, 0, 4000}));
  EXPECT_FALSE(a.add({false, 3, 90 * 64, 0}));
  EXPECT_FALSE(a.add({false, 4, 270 * 64, 2000}));
  EXPECT_FALSE(a.add({false, 4, 359 * 64, 2000}));
  EXPECT_TRUE(a.add({true, 5, 10, 8}));
  const io::Scan& s = a.completed();
  ASSERT_EQ(s.size(), 4u);
  EXPECT_FLOAT_EQ(s.range_m[0], 1.0f);
  EXPECT_FLOAT_EQ(s.range_m[1], 0.0f);  // no return stays 0
  EXPECT_FLOAT_EQ(s.bearing_rad[2], float(std::numbers::pi / 2));
  EXPECT_EQ(s.quality[2], 4);
  EXPECT_EQ(a.revolutions(), 1u);
}

TEST(ScanAssembler, TakeSwapsBuffersWithoutAllocatingOnceWarm) {
  ScanAssembler a(8);
  io::Scan out(8);
  std::vector<const float*> seen;
  a.add({true, 1, 0, 4});
  for (int round = 0; round < 4; ++round) {
    a.add({false, 1, 300 * 64, 8});
    ASSERT_TRUE(a.add({true, 1, 0, 4}));
    a.take(out);
    EXPECT_EQ(out.size(), 2u);
    seen.push_back(out.range_m.data());
  }
  // The storage only rotates among the same three buffers (building, completed, out).
  EXPECT_EQ(seen[3], seen[0]);
  EXPECT_GE(out.range_m.capacity(), 8u);
}

TEST(ScanAssembler, DropsARevolutionLongerThanMaxBeams) {
  ScanAssembler a(3);
  a.add({true, 1, 0, 4});
  for (int i = 1; i < 6; ++i) a.add({false, 1, std::uint16_t(i * 64), 4});
  EXPECT_FALSE(a.add({true, 1, 0, 4}));
  EXPECT_EQ(a.dropped_revolutions(), 1u);
  a.add({false, 1, 300 * 64, 4});
  EXPECT_TRUE(a.add({true, 1, 0, 4}));
  EXPECT_EQ(a.completed().size(), 2u);
}

TEST(ScanAssembler, AStartFlagWhereTheAngleDoesNotWrapIsNotBelieved) {
  ScanAssembler a(16);
  a.add({true, 1, 0, 4});
  a.add({false, 1, 100 * 64, 4});
  EXPECT_FALSE(a.add({true, 1, 50 * 64, 4}));  // a bogus node of a misaligned read
  a.add({false, 1, 359 * 64, 4});
  EXPECT_TRUE(a.add({true, 1, 32, 4}));
  EXPECT_EQ(a.completed().size(), 4u);
  EXPECT_EQ(a.spurious_starts(), 1u);
}

TEST(ScanAssembler, AWrapWithoutAStartFlagClosesTheRevolution) {
  ScanAssembler a(16);
  a.add({true, 1, 0, 4});
  a.add({false, 1, 180 * 64, 4});
  a.add({false, 1, 359 * 64, 4});
  EXPECT_TRUE(a.add({false, 1, 64, 4}));  // the start node was lost on the line
  EXPECT_EQ(a.completed().size(), 3u);
  EXPECT_EQ(a.implicit_starts(), 1u);
}

}  // namespace
}  // namespace floorcast::lidar

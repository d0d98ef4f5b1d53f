// The telemetry writer allocates nothing per cycle (the run loop's rule: issue 12), counted
// over every operator new of this binary (floorcast::counting_new).
#include <gtest/gtest.h>

#include "floorcast/robot/telemetry_csv.hpp"
#include "floorcast/testing/allocations.hpp"
#include "floorcast/testing/testing.hpp"

namespace floorcast::robot {
namespace {

TEST(TelemetryCsv, ACycleAllocatesNothingFlushesIncluded) {
  testing::TempDir tmp;
  TelemetryCsv csv(tmp / "run.csv");
  csv.cycle(0.0, {1, 2, 3, 4, 10}, true, true, 0);  // warm-up
  const long before = testing::allocation_count();
  for (int i = 1; i <= 5000; ++i)  // ~250 KiB: dozens of flushes
    csv.cycle(i * 0.1, {1.5, 2.5, 3.5, 4.5, 12.25}, i % 3 == 0, i % 3 == 0, i / 1000);
  EXPECT_EQ(testing::allocation_count() - before, 0);
  csv.close();
}

}  // namespace
}  // namespace floorcast::robot

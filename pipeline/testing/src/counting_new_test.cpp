// The counter the no-allocation tests rely on counts: without this, a replacement that was not
// linked would make every one of them pass.
#include <gtest/gtest.h>

#include <memory>
#include <vector>

#include "floorcast/testing/allocations.hpp"

TEST(CountingNew, CountsEveryOperatorNew) {
  const long before = floorcast::testing::allocation_count();
  auto one = std::make_unique<int>(7);
  std::vector<double> many(100);
  EXPECT_EQ(floorcast::testing::allocation_count() - before, 2);
  EXPECT_EQ(*one + int(many.size()), 107);
}

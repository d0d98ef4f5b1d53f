#include "floorcast/core/limits.hpp"

#include <gtest/gtest.h>

#include <limits>

#include "floorcast/core/error.hpp"
#include "floorcast/core/geometry.hpp"

namespace floorcast::core {
namespace {

std::string message_of(const Quantity& q, double v, std::string_view what) {
  try {
    q.check(v, what);
  } catch (const Error& e) {
    return e.what();
  }
  return "";
}

TEST(Limits, AcceptsTheBoundsAndRefusesBeyond) {
  EXPECT_EQ(limits::kCellSize.check(0.05, "--res"), 0.05);
  EXPECT_EQ(limits::kCellSize.check(1e-3, "--res"), 1e-3);
  EXPECT_EQ(limits::kCellSize.check(10.0, "--res"), 10.0);
  EXPECT_THROW(limits::kCellSize.check(0.0, "--res"), Error);
  EXPECT_THROW(limits::kCellSize.check(-0.05, "--res"), Error);
  EXPECT_THROW(limits::kCellSize.check(1e-40, "--res"), Error);
  EXPECT_THROW(limits::kCellSize.check(std::numeric_limits<double>::quiet_NaN(), "--res"), Error);
  EXPECT_THROW(limits::kCellSize.check(std::numeric_limits<double>::infinity(), "--res"), Error);
  EXPECT_EQ(limits::kFloorLength.check(0.0, "--erode"), 0.0);  // off
  EXPECT_THROW(limits::kFloorLength.check(1e9, "--gap-close"), Error);
  EXPECT_THROW(limits::kNonNegative.check(-0.1, "--odometry-noise"), Error);
}

TEST(Limits, MessageNamesTheInputTheRangeAndTheLikelySlip) {
  const std::string m = message_of(limits::kCellSize, 50.0, "--res");
  EXPECT_NE(m.find("--res"), std::string::npos) << m;
  EXPECT_NE(m.find("0.001 .. 10 m"), std::string::npos) << m;
  EXPECT_NE(m.find("millimetres? 50 mm = 0.05 m"), std::string::npos) << m;
  const std::string tiny = message_of(limits::kCellSize, 1e-40, "resolution_m");
  EXPECT_EQ(tiny.find("was it given"), std::string::npos) << tiny;
  const std::string nan =
      message_of(limits::kMaxRange, std::numeric_limits<double>::quiet_NaN(), "max_range_m");
  EXPECT_NE(nan.find("not a finite maximum range"), std::string::npos) << nan;
}

TEST(Limits, GridGeometryAppliesThem) {
  EXPECT_NO_THROW(GridGeometry(10, 10, 0.05, {-3.0, 2.0}));
  EXPECT_THROW(GridGeometry(10, 10, 1e-40), Error);
  EXPECT_THROW(GridGeometry(10, 10, 1e307), Error);
  EXPECT_THROW(GridGeometry(10, 10, 0.05, {1e20, 0.0}), Error);
  // The far corner counts too: a plausible origin with a grid reaching beyond 100 km.
  EXPECT_THROW(GridGeometry(1000, 1000, 10.0, {99'000.0, 0.0}), Error);
}

}  // namespace
}  // namespace floorcast::core

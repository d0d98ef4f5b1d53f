#include "floorcast/core/pose.hpp"

#include <gtest/gtest.h>

#include <numbers>

#include "floorcast/core/angle_bins.hpp"

namespace floorcast::core {
namespace {
constexpr double kPi = std::numbers::pi;

TEST(WrapAngle, MapsIntoHalfOpenRange) {
  EXPECT_DOUBLE_EQ(wrap_angle(0.0), 0.0);
  EXPECT_DOUBLE_EQ(wrap_angle(kPi), -kPi);
  EXPECT_DOUBLE_EQ(wrap_angle(-kPi), -kPi);
  EXPECT_NEAR(wrap_angle(3 * kPi + 0.1), -kPi + 0.1, 1e-12);
  EXPECT_NEAR(wrap_angle(-2 * kPi - 0.2), -0.2, 1e-12);
  EXPECT_NEAR(angle_diff(0.1, 2 * kPi - 0.1), 0.2, 1e-12);
}

TEST(Pose2, ComposeAndInverse) {
  const Pose2 a{1.0, 2.0, kPi / 2};
  const Pose2 d{1.0, 0.0, 0.0};
  const Pose2 b = a.compose(d);
  EXPECT_NEAR(b.x, 1.0, 1e-12);
  EXPECT_NEAR(b.y, 3.0, 1e-12);
  const Pose2 back = a.between(b);
  EXPECT_NEAR(back.x, 1.0, 1e-12);
  EXPECT_NEAR(back.y, 0.0, 1e-12);
  EXPECT_NEAR(back.theta, 0.0, 1e-12);
  const Pose2 id = a.compose(a.inverse());
  EXPECT_NEAR(id.x, 0.0, 1e-12);
  EXPECT_NEAR(id.y, 0.0, 1e-12);
  EXPECT_NEAR(id.theta, 0.0, 1e-12);
}

TEST(AngleBins, NearestAndAngle) {
  const AngleBins bins(360);
  EXPECT_NEAR(bins.angle(90), kPi / 2, 1e-12);
  EXPECT_EQ(bins.nearest(0.0), 0);
  EXPECT_EQ(bins.nearest(kPi / 2), 90);
  EXPECT_EQ(bins.nearest(-kPi / 180), 359);
  EXPECT_EQ(bins.nearest(2 * kPi - 0.4 * kPi / 180), 0);
  EXPECT_EQ(bins.nearest(10 * kPi + kPi / 180), 1);
  EXPECT_THROW(AngleBins(0), Error);
  EXPECT_THROW(AngleBins(3601), Error);
}

}  // namespace
}  // namespace floorcast::core

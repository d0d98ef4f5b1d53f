#include "floorcast/core/parse.hpp"

#include <gtest/gtest.h>

#include <numbers>
#include <string>

#include "floorcast/core/error.hpp"
#include "floorcast/core/time.hpp"
#include "floorcast/core/union_find.hpp"

namespace floorcast::core {
namespace {

TEST(ParseNumberList, ParsesWithSpacesAndSigns) {
  const auto v = parse_number_list(" 1.5, -2,3e-1 ", "--x", 1, 5);
  ASSERT_EQ(v.size(), 3u);
  EXPECT_DOUBLE_EQ(v[0], 1.5);
  EXPECT_DOUBLE_EQ(v[1], -2.0);
  EXPECT_DOUBLE_EQ(v[2], 0.3);
}

TEST(ParseNumberList, NamesTheOptionAndTheBadElement) {
  try {
    parse_number_list("1,abc,3", "--initial", 3, 3);
    FAIL();
  } catch (const Error& e) {
    {
      const std::string m = e.what();
      EXPECT_NE(m.find("--initial"), std::string::npos) << m;
      EXPECT_NE(m.find("element 2"), std::string::npos) << m;
    }
  }
  EXPECT_THROW(parse_number_list("1,,3", "--x", 3, 3), Error);
  EXPECT_THROW(parse_number_list("1,2,", "--x", 2, 3), Error);
  EXPECT_THROW(parse_number_list("nan,2", "--x", 2, 2), Error);
  EXPECT_THROW(parse_number_list("1,2", "--x", 3, 3), Error);
  EXPECT_THROW(parse_number_list("1,2,3,4", "--x", 2, 3), Error);
}

TEST(ParsePose, PointAndPose) {
  const Vec2 p = parse_point("1,2", "--to");
  EXPECT_DOUBLE_EQ(p.x, 1);
  EXPECT_DOUBLE_EQ(p.y, 2);
  const Pose2 q = parse_pose("1,2,0.5", "--initial");
  EXPECT_DOUBLE_EQ(q.theta, 0.5);
  EXPECT_THROW(parse_pose("1,2", "--initial"), Error);
}

TEST(ParsePose, UnitsOnEveryElement) {
  const Vec2 p = parse_point("150cm, 2000mm", "--to");
  EXPECT_DOUBLE_EQ(p.x, 1.5);
  EXPECT_DOUBLE_EQ(p.y, 2.0);
  const Pose2 q = parse_pose("1m,-30cm,90deg", "--initial");
  EXPECT_DOUBLE_EQ(q.x, 1.0);
  EXPECT_DOUBLE_EQ(q.y, -0.3);
  EXPECT_DOUBLE_EQ(q.theta, std::numbers::pi / 2);
  EXPECT_DOUBLE_EQ(parse_pose("0,0,-6.28", "--start").theta, -6.28);  // a full turn is fine
}

std::string error_of(auto&& f) {
  try {
    f();
  } catch (const Error& e) {
    return e.what();
  }
  return "(no error)";
}

TEST(ParsePose, AHeadingImplausibleInRadiansNamesTheDegreesSlip) {
  EXPECT_EQ(error_of([] { parse_pose("1,2,-20", "--initial"); }),
            "--initial theta: -20 rad is outside the plausible heading range -6.283185307 .. "
            "6.283185307 rad (was it given in degrees? write -20deg = -0.3490658504 rad)");
  EXPECT_EQ(error_of([] { parse_pose("1,2,1000", "--initial"); }),
            "--initial theta: 1000 rad is outside the plausible heading range -6.283185307 .. "
            "6.283185307 rad");
  EXPECT_EQ(error_of([] { parse_pose("1,2,3m", "--start"); }),
            "--start theta: unknown angle unit 'm': expected deg or rad");
  EXPECT_EQ(error_of([] { parse_point("1deg,2", "--goal"); }),
            "--goal x: unknown length unit 'deg': expected mm, cm or m");
  EXPECT_EQ(error_of([] { parse_pose("1,,2", "--start"); }), "--start: '1,,2': element 2 is empty");
  EXPECT_EQ(error_of([] { parse_pose("1,2", "--start"); }),
            "--start: '1,2' has 2 values; expected 3");
}

TEST(ParsePose, SigmasInTheirUnitsAndBounds) {
  const PoseSigma s = parse_pose_sigma("10cm,0.1,3deg", "--initial-sigma");
  EXPECT_DOUBLE_EQ(s.x_m, 0.1);
  EXPECT_DOUBLE_EQ(s.y_m, 0.1);
  EXPECT_DOUBLE_EQ(s.theta_rad, 3 * std::numbers::pi / 180);
  EXPECT_DOUBLE_EQ(parse_pose_sigma("0,0,0", "s").theta_rad, 0.0);
  // 5000 m for a robot's deviation, a heading deviation of 10 rad (10 degrees meant).
  EXPECT_NE(error_of([] {
              parse_pose_sigma("5000,0.1,0.05", "--initial-sigma");
            }).find("--initial-sigma x: 5000 m is outside the plausible length range"),
            std::string::npos);
  EXPECT_EQ(error_of([] { parse_pose_sigma("0.1,0.1,10", "--initial-sigma"); }),
            "--initial-sigma theta: 10 rad is outside the plausible heading deviation range 0 .. "
            "3.141592654 rad (was it given in degrees? write 10deg = 0.1745329252 rad)");
  EXPECT_NE(error_of([] {
              parse_pose_sigma("0.1,-0.1,0", "--initial-sigma");
            }).find("--initial-sigma y: -0.1 m"),
            std::string::npos);
}

TEST(Time, SecondsRoundTripToTheNanosecond) {
  EXPECT_EQ(seconds(1.5).count(), 1'500'000'000);
  EXPECT_DOUBLE_EQ(to_seconds(time_at(975.25)), 975.25);
  const TimePoint t = time_at(10.0) + seconds(0.015);
  EXPECT_NEAR(to_seconds(t), 10.015, 1e-12);
  // Beyond int64 nanoseconds (or NaN): refused, not undefined behaviour.
  EXPECT_EQ(to_seconds(time_at(-4e9)), -4e9);
  EXPECT_THROW(time_at(1.43186e10), Error);
  EXPECT_THROW(seconds(1e300), Error);
  EXPECT_THROW(seconds(std::nan("")), Error);
}

TEST(UnionFind, SmallestMemberIsTheRoot) {
  UnionFind u(8);
  u.reset(6);
  EXPECT_TRUE(u.unite(4, 5));
  EXPECT_TRUE(u.unite(5, 2));
  EXPECT_FALSE(u.unite(4, 2));
  EXPECT_EQ(u.find(4), 2);
  EXPECT_EQ(u.find(5), 2);
  EXPECT_TRUE(u.is_root(0));
  EXPECT_EQ(u.add(), 6);
  EXPECT_EQ(u.find(6), 6);
}

}  // namespace
}  // namespace floorcast::core

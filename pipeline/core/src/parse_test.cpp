#include "floorcast/core/parse.hpp"

#include <gtest/gtest.h>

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

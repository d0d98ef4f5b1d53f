#include "floorcast/report/csv.hpp"

#include <gtest/gtest.h>

#include "floorcast/core/error.hpp"
#include "floorcast/testing/testing.hpp"

namespace floorcast::report {
namespace {

std::string error_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const core::Error& e) {
    return e.what();
  }
  return "(no error)";
}

TEST(CsvReader, ReadsFieldsSkipsBlankLinesAndCarriageReturns) {
  testing::TempDir tmp;
  const auto p = tmp / "a.csv";
  testing::write_text(p, "t,n,flag\r\n1.5,3,1\r\n\n  \n-2e-3,-1,0\n");
  CsvReader csv(p, {"t", "n", "flag"});
  ASSERT_TRUE(csv.next());
  EXPECT_EQ(csv.line(), 2u);
  EXPECT_DOUBLE_EQ(csv.number(0), 1.5);
  EXPECT_EQ(csv.integer(1, 0, 9), 3);
  EXPECT_TRUE(csv.flag(2));
  ASSERT_TRUE(csv.next());
  EXPECT_EQ(csv.line(), 5u);
  EXPECT_DOUBLE_EQ(csv.number(0), -0.002);
  EXPECT_EQ(csv.integer(1, -1, 9), -1);
  EXPECT_FALSE(csv.flag(2));
  EXPECT_FALSE(csv.next());
}

TEST(CsvReader, TheLastColumnMayTakeTheRestOfTheLine) {
  testing::TempDir tmp;
  const auto p = tmp / "e.csv";
  testing::write_text(p, "t,kind,detail\n1,bump,3 1.5,2.0\n2,start,\n");
  CsvReader csv(p, {"t", "kind", "detail"}, true);
  ASSERT_TRUE(csv.next());
  EXPECT_EQ(csv.field(2), "3 1.5,2.0");
  ASSERT_TRUE(csv.next());
  EXPECT_TRUE(csv.empty(2));
}

TEST(CsvReader, ErrorsNameFileLineAndColumn) {
  testing::TempDir tmp;
  const auto p = tmp / "bad.csv";
  const std::string f = p.string();
  testing::write_text(p, "t,x\n");
  EXPECT_EQ(error_of([&] { CsvReader(p, {"t", "y"}); }), f + ":1: header is 't,x', expected 't,y'");
  testing::write_text(p, "");
  EXPECT_NE(error_of([&] { CsvReader(p, {"t"}); }).find("empty file"), std::string::npos);

  testing::write_text(p, "t,x\n1,2\n1.0,abc\n");
  {
    CsvReader csv(p, {"t", "x"});
    ASSERT_TRUE(csv.next());
    ASSERT_TRUE(csv.next());
    EXPECT_EQ(error_of([&] { csv.number(1); }), f + ":3:5: x: expected a number, got 'abc'");
    EXPECT_EQ(error_of([&] { csv.number(0, 2.0); }),
              f + ":3:1: t: expected a number in [2, 1e+300], got 1");
    EXPECT_EQ(error_of([&] { csv.flag(1); }), f + ":3:5: x: expected 0 or 1, got 'abc'");
  }
  testing::write_text(p, "t,x\n1\n");
  EXPECT_EQ(error_of([&] {
              CsvReader csv(p, {"t", "x"});
              csv.next();
            }),
            f + ":2:2: only 1 of the 2 fields (t,x)");
  testing::write_text(p, "t,x\n1,2,3\n");
  EXPECT_EQ(error_of([&] {
              CsvReader csv(p, {"t", "x"});
              csv.next();
            }),
            f + ":2:4: more than 2 fields (t,x)");
  for (const char* bad : {"nan", "inf", " 1", "1 ", "0x10", ""}) {
    testing::write_text(p, std::string("t,x\n") + bad + ",1\n");
    CsvReader csv(p, {"t", "x"});
    ASSERT_TRUE(csv.next());
    EXPECT_THROW(csv.number(0), core::Error) << "'" << bad << "'";
  }
  testing::write_text(p, "t,x\n1.5,99999999999\n");
  CsvReader csv(p, {"t", "x"});
  ASSERT_TRUE(csv.next());
  EXPECT_THROW(csv.integer(0, 0, 9), core::Error);
  EXPECT_THROW(csv.integer(1, 0, 1 << 30), core::Error);
}

}  // namespace
}  // namespace floorcast::report

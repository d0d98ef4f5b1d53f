#include "floorcast/robot/telemetry_csv.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "floorcast/core/error.hpp"
#include "floorcast/testing/testing.hpp"

namespace floorcast::robot {
namespace {

namespace fs = std::filesystem;

TEST(TelemetryCsv, WritesTheContractsColumnsUnderATemporaryNameUntilClosed) {
  testing::TempDir tmp;
  const fs::path target = tmp / "run.csv";
  TelemetryCsv csv(target);
  EXPECT_FALSE(fs::exists(target));
  EXPECT_TRUE(fs::exists(csv.temp_path()));
  EXPECT_EQ(csv.temp_path().parent_path(), tmp.path());
  EXPECT_EQ(csv.temp_path().filename().string().rfind("run.csv.tmp.", 0), 0u);
  csv.cycle(0.1, {1.25, 2.5, 3.0625, 0.5, 7.75}, true, true, 3);
  csv.cycle(0.2, {1, 0, 0, 0.25, 1.5}, false, false, 14);
  EXPECT_EQ(csv.rows(), 2u);
  EXPECT_FALSE(fs::exists(target));
  csv.close();
  EXPECT_TRUE(fs::exists(target));
  EXPECT_FALSE(fs::exists(csv.temp_path()));
  EXPECT_EQ(testing::read_text(target),
            "t,sensors_ms,lidar_ms,localization_ms,navigation_ms,total_ms,scan,updated,module\n"
            "0.1000,1.250,2.500,3.062,0.500,7.750,1,1,3\n"
            "0.2000,1.000,0.000,0.000,0.250,1.500,0,0,14\n");
  csv.close();  // idempotent
  EXPECT_THROW(csv.cycle(0.3, {}, false, false, 0), core::Error);
}

TEST(TelemetryCsv, TheDestructorCommitsAndLongRunsAreFlushedAsTheyGo) {
  testing::TempDir tmp;
  const fs::path target = tmp / "long.csv";
  fs::path temp;
  {
    TelemetryCsv csv(target);
    temp = csv.temp_path();
    for (int i = 0; i < 1000; ++i) csv.cycle(i * 0.1, {1, 2, 3, 4, 10}, i % 2 == 0, false, 0);
    // What a crash would leave: the rows flushed so far, in the .tmp file (at least all but
    // the last 4 KiB).
    const auto flushed = testing::read_text(temp);
    EXPECT_GT(flushed.size(), 1000u * 30u - 4096u);
    EXPECT_EQ(flushed.back(), '\n');
  }
  EXPECT_FALSE(fs::exists(temp));
  const auto text = testing::read_text(target);
  std::size_t lines = 0;
  for (char c : text) lines += c == '\n';
  EXPECT_EQ(lines, 1001u);
  EXPECT_NE(text.find("\n99.9000,1.000,2.000,3.000,4.000,10.000,0,0,0\n"), std::string::npos);
}

TEST(TelemetryCsv, RefusesANonFiniteStageAndAMissingDirectory) {
  testing::TempDir tmp;
  TelemetryCsv csv(tmp / "x.csv");
  CycleTimes bad;
  bad.total_ms = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THROW(csv.cycle(1.0, bad, true, true, 0), core::Error);
  EXPECT_THROW(csv.cycle(INFINITY, {}, true, true, 0), core::Error);
  EXPECT_EQ(csv.rows(), 0u);
  EXPECT_THROW(TelemetryCsv(tmp / "missing" / "x.csv"), core::Error);
}

}  // namespace
}  // namespace floorcast::robot

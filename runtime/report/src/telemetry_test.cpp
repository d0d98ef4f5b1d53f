#include "floorcast/report/telemetry.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <sstream>

#include "floorcast/core/error.hpp"
#include "floorcast/robot/telemetry_csv.hpp"
#include "floorcast/testing/testing.hpp"

namespace floorcast::report {
namespace {

// The robot's writer and this reader agree on the format (both ends of the contract).
TEST(Telemetry, RoundTripsTheRobotsWriter) {
  testing::TempDir tmp;
  const auto p = tmp / "run.csv";
  {
    robot::TelemetryCsv csv(p);
    for (int i = 0; i < 50; ++i)
      csv.cycle(0.1 * i, {0.5 + i, 1.25, i % 2 ? 3.5 : 0.0, 0.75, 6.0 + i}, i % 2 == 1, i % 4 == 1,
                i < 25 ? 0 : 1);
  }
  const auto rows = read_telemetry(p);
  ASSERT_EQ(rows.size(), 50u);
  EXPECT_NEAR(rows[7].t_s, 0.7, 1e-9);
  EXPECT_NEAR(rows[7].ms[0], 7.5, 1e-9);
  EXPECT_NEAR(rows[7].ms[2], 3.5, 1e-9);
  EXPECT_NEAR(rows[7].ms[4], 13.0, 1e-9);
  EXPECT_TRUE(rows[5].scan);
  EXPECT_TRUE(rows[5].updated);
  EXPECT_FALSE(rows[6].scan);
  EXPECT_EQ(rows[24].module, 0);
  EXPECT_EQ(rows[25].module, 1);
  EXPECT_EQ(robot::kTelemetryHeader, std::string("t,") + kStageColumns[0] + "," + kStageColumns[1] +
                                         "," + kStageColumns[2] + "," + kStageColumns[3] + "," +
                                         kStageColumns[4] + ",scan,updated,module");
}

TEST(Telemetry, PercentileIsTheNearestRank) {
  // 1..100: the p-th percentile is p itself (rank ceil(p/100 * 100)).
  std::vector<double> v;
  for (int i = 100; i >= 1; --i) v.push_back(i);
  EXPECT_EQ(percentile(v, 50), 50);
  EXPECT_EQ(percentile(v, 99), 99);
  EXPECT_EQ(percentile(v, 99.5), 100);
  EXPECT_EQ(percentile(v, 100), 100);
  EXPECT_EQ(percentile(v, 0), 1);
  EXPECT_EQ(percentile({7, 3, 5}, 50), 5);  // rank ceil(1.5) = 2
  EXPECT_EQ(percentile({4}, 99), 4);
  EXPECT_THROW(percentile({}, 50), core::Error);
  EXPECT_THROW(percentile({1}, 101), core::Error);
}

TEST(Telemetry, StatsPerStageAndTheCycleRate) {
  std::vector<TelemetryRow> rows;
  for (int i = 0; i < 200; ++i) {
    TelemetryRow r;
    r.t_s = 0.1 * i;  // 10 Hz
    for (std::size_t k = 0; k < kStages; ++k) r.ms[k] = double((i * 37) % 200) * (k + 1) / 10.0;
    r.scan = i % 2 == 0;
    r.updated = i % 4 == 0;
    rows.push_back(r);
  }
  const auto s = telemetry_stats(rows);
  EXPECT_EQ(s.cycles, 200u);
  EXPECT_EQ(s.scans, 100u);
  EXPECT_EQ(s.updates, 50u);
  ASSERT_TRUE(s.rate_hz);
  EXPECT_NEAR(*s.rate_hz, 10.0, 1e-9);
  // (i * 37) % 200 is a permutation of 0..199 (37 and 200 coprime): values k+1 times 0..19.9.
  for (std::size_t k = 0; k < kStages; ++k) {
    const double u = (k + 1) / 10.0;
    EXPECT_NEAR(s.stages[k].p50, 99 * u, 1e-9) << k;
    EXPECT_NEAR(s.stages[k].p90, 179 * u, 1e-9) << k;
    EXPECT_NEAR(s.stages[k].p99, 197 * u, 1e-9) << k;
    EXPECT_NEAR(s.stages[k].max, 199 * u, 1e-9) << k;
  }
  std::ostringstream out;
  print_telemetry_stats(out, s);
  EXPECT_NE(out.str().find("total             49.500    89.500    98.500    99.500"),
            std::string::npos)
      << out.str();
  EXPECT_NE(out.str().find("10.00 Hz"), std::string::npos) << out.str();
  EXPECT_FALSE(telemetry_stats({rows[0]}).rate_hz);
  EXPECT_THROW(telemetry_stats({}), core::Error);
}

TEST(Telemetry, RefusesMalformedRowsNamingLineAndColumn) {
  testing::TempDir tmp;
  const auto p = tmp / "t.csv";
  const std::string h = std::string(robot::kTelemetryHeader) + "\n";
  auto error = [&](const std::string& body) {
    testing::write_text(p, h + body);
    try {
      read_telemetry(p);
    } catch (const core::Error& e) {
      return std::string(e.what());
    }
    return std::string("(accepted)");
  };
  const std::string f = p.string();
  EXPECT_EQ(error("0.1,1,1,1,1,1,1,1,0\n0.2,1,1,-1,1,1,1,1,0\n"),
            f + ":3:9: localization_ms: expected a number in [0, 1e+300], got -1");
  EXPECT_EQ(error("0.2,1,1,1,1,1,1,1,0\n0.1,1,1,1,1,1,1,1,0\n"),
            f + ":3:1: t: time goes back (0.1 s after 0.2 s on the line before)");
  EXPECT_EQ(error("0.1,1,1,1,1,1,2,1,0\n"), f + ":2:15: scan: expected 0 or 1, got '2'");
  EXPECT_EQ(error("0.1,1,1,1,1,1,1,1,x\n"), f + ":2:19: module: expected an integer, got 'x'");
  EXPECT_EQ(error("0.1,1,1,1,1\n"),
            f + ":2:12: only 5 of the 9 fields (" + std::string(robot::kTelemetryHeader) + ")");
  EXPECT_EQ(error(""), "(accepted)");  // a header alone is an empty run, not an error
}

// Reads back the PNG's pixels from the canvas the plot is made of.
TEST(Telemetry, PlotHasFivePanelsTheDataAndTheTargetLine) {
  std::vector<TelemetryRow> rows;
  for (int i = 0; i <= 100; ++i) {
    TelemetryRow r;
    r.t_s = 0.1 * i;
    r.ms = {1, 2, 3, 4, 10.0 + (i == 50 ? 20 : 0)};
    rows.push_back(r);
  }
  const auto c = telemetry_plot(rows);
  EXPECT_EQ(c.width(), 1000);
  EXPECT_EQ(c.height(), 5 * 260 + 10);
  auto count = [&](picture::Rgb colour, int y0, int y1) {
    int n = 0;
    for (int y = y0; y < y1; ++y)
      for (int x = 0; x < c.width(); ++x) {
        const auto p = c.at(x, y);
        n += p.r == colour.r && p.g == colour.g && p.b == colour.b;
      }
    return n;
  };
  for (int k = 0; k < 5; ++k) {
    EXPECT_GT(count(picture::kBlue, k * 260, (k + 1) * 260), 800) << "panel " << k;
    EXPECT_GT(count(picture::kBlack, k * 260, (k + 1) * 260), 500) << "panel " << k << " labels";
  }
  // The target only on the total's panel: a 2-pixel line across the plot area, and its label.
  EXPECT_EQ(count(picture::kRed, 0, 4 * 260), 0);
  EXPECT_GT(count(picture::kRed, 4 * 260, 5 * 260), 900);
  testing::TempDir tmp;
  plot_telemetry(rows, tmp / "cycle.png");
  EXPECT_EQ(testing::read_text(tmp / "cycle.png").substr(1, 3), "PNG");
  EXPECT_THROW(plot_telemetry(rows, tmp / "cycle.jpg"), core::Error);
  EXPECT_THROW(telemetry_plot({}), core::Error);
}

}  // namespace
}  // namespace floorcast::report

#include "floorcast/robot/loop.hpp"

#include <gtest/gtest.h>

#include <vector>

#include "floorcast/io_testing/fakes.hpp"

namespace floorcast::robot {
namespace {

using io::testing::FakeBase;
using io::testing::FakeClock;
using io::testing::FakeScanSource;

// Records what the loop hands it and answers with the odometry it got, shifted.
class RecordingLocalizer final : public Localizer {
 public:
  std::vector<core::Pose2> odometry;
  std::vector<std::uint32_t> sequences;
  std::vector<std::size_t> beams;
  Estimate update(const core::Pose2& odom, const io::Scan& scan) override {
    odometry.push_back(odom);
    sequences.push_back(scan.sequence);
    beams.push_back(scan.size());
    Estimate e;
    e.stamp = scan.stamp;
    e.pose = {odom.x + 1, odom.y, odom.theta};
    e.updated = scan.sequence % 2 == 0;  // every other scan "gated out"
    return e;
  }
};

class RecordingSink final : public EstimateSink {
 public:
  std::vector<Estimate> estimates;
  void publish(const Estimate& e) override { estimates.push_back(e); }
};

io::Scan scan_at(double t, std::uint32_t seq, std::size_t beams) {
  io::Scan s;
  s.stamp = core::time_at(t);
  s.sequence = seq;
  for (std::size_t i = 0; i < beams; ++i) s.push(float(i) * 0.01f, 1.0f + float(i));
  return s;
}

TEST(Loop, ScanThenOdometryThenEstimateThenStop) {
  FakeClock clock;
  FakeScanSource scans;
  FakeBase base;
  RecordingLocalizer localizer;
  RecordingSink sink;
  Loop loop({clock, scans, base, localizer, sink, &base});

  // Nothing yet: no scan, the base is told to stop anyway.
  EXPECT_EQ(loop.step(), Cycle::NoScan);
  ASSERT_EQ(base.commands.size(), 1u);
  EXPECT_TRUE(base.commands[0].is_stop());

  // A scan but no valid base state: dropped, nothing published.
  scans.push(scan_at(1.0, 1, 3));
  EXPECT_EQ(loop.step(), Cycle::NoOdometry);
  EXPECT_TRUE(sink.estimates.empty());

  base.state.valid = true;
  base.state.odometry = {2, 3, 0.5};
  scans.push(scan_at(1.2, 2, 4));
  scans.push(scan_at(1.4, 3, 5));
  EXPECT_EQ(loop.step(), Cycle::Localized);
  base.state.odometry = {2.5, 3, 0.5};
  EXPECT_EQ(loop.step(), Cycle::Localized);
  EXPECT_EQ(loop.step(), Cycle::NoScan);

  ASSERT_EQ(localizer.sequences, (std::vector<std::uint32_t>{2, 3}));
  EXPECT_EQ(localizer.beams, (std::vector<std::size_t>{4, 5}));
  EXPECT_DOUBLE_EQ(localizer.odometry[1].x, 2.5);  // the state polled after that scan
  ASSERT_EQ(sink.estimates.size(), 2u);
  EXPECT_EQ(sink.estimates[0].stamp, core::time_at(1.2));
  EXPECT_DOUBLE_EQ(sink.estimates[1].pose.x, 3.5);
  EXPECT_EQ(base.commands.size(), 5u);  // one stop per cycle: nothing drives yet
  for (const auto& c : base.commands) EXPECT_TRUE(c.is_stop());

  const LoopStats& st = loop.stats();
  EXPECT_EQ(st.cycles, 5u);
  EXPECT_EQ(st.scans, 3u);
  EXPECT_EQ(st.no_scan, 2u);
  EXPECT_EQ(st.no_odometry, 1u);
  EXPECT_EQ(st.updates, 1u);  // sequence 2 updated, 3 gated
}

TEST(Loop, RunsWithoutADriveSink) {
  FakeClock clock;
  FakeScanSource scans;
  FakeBase base;
  base.state.valid = true;
  RecordingLocalizer localizer;
  RecordingSink sink;
  Loop loop({clock, scans, base, localizer, sink, nullptr});
  scans.push(scan_at(0.5, 0, 2));
  EXPECT_EQ(loop.step(), Cycle::Localized);
  EXPECT_EQ(loop.step(), Cycle::NoScan);
  EXPECT_EQ(sink.estimates.size(), 1u);
  EXPECT_TRUE(base.commands.empty());
}

}  // namespace
}  // namespace floorcast::robot

// The robot loop allocates nothing per cycle (DESIGN.md "The loop allocates nothing"): every
// operator new in this test binary is counted, and cycles of the loop — over the log-backed
// sources as `floorcast replay` runs it, and over irregular bearings that MclLocalizer bins —
// must not move the counter once constructed.
#include <gtest/gtest.h>

#include <numbers>

#include "floorcast/io_testing/fakes.hpp"
#include "floorcast/replay/log_sources.hpp"
#include "floorcast/replay_testing/synthetic_log.hpp"
#include "floorcast/robot/loop.hpp"
#include "floorcast/robot/mcl_localizer.hpp"
#include "floorcast/testing/allocations.hpp"

namespace floorcast::replay {
namespace {

class CountingSink final : public robot::EstimateSink {
 public:
  std::size_t published = 0;
  void publish(const robot::Estimate&) override { ++published; }
};

TEST(LoopAllocation, ACycleAllocatesNothing) {
  const auto g = testing::small_room();
  const mcl::testing::InMemoryTable t(g, 360, 12.0, 0.001);
  const logs::Log log = testing::drive_log(g);
  mcl::MclConfig c;
  c.gating.min_distance_m = 0;
  robot::MclLocalizer localizer(c, t.view);
  localizer.filter().init_gaussian(*log.scans[0].reference,
                                   Eigen::Vector3d(0.01, 0.01, 0.003).asDiagonal());

  // As floorcast replay: log-backed sources, reference odometry through the motion noise.
  LogScanSource scans(log, 0, log.scans.size());
  const LogClock clock(scans);
  ReferenceOdometry base(scans, mcl::MotionConfig{}, 7);
  CountingSink sink;
  robot::LoopConfig lc;
  lc.max_beams = 360;
  robot::Loop loop({clock, scans, base, localizer, sink, nullptr}, lc);
  const long before = floorcast::testing::allocation_count();
  while (loop.step() != robot::Cycle::NoScan) {
  }
  EXPECT_EQ(floorcast::testing::allocation_count() - before, 0);
  EXPECT_EQ(sink.published, log.scans.size());

  // Irregular bearings (binned by the localizer), and a base that is driven.
  io::testing::FakeClock fclock;
  io::testing::FakeScanSource fscans;
  io::testing::FakeBase fbase;
  fbase.state.valid = true;
  fbase.commands.reserve(64);
  for (int k = 0; k < 10; ++k) {
    io::Scan s;
    for (int i = 0; i < 360; ++i)
      s.push(float((i + 0.3 * (i % 3)) * std::numbers::pi / 180), 2.0f + 0.001f * float(i));
    fscans.push(std::move(s));
  }
  robot::Loop driven({fclock, fscans, fbase, localizer, sink, &fbase}, lc);
  const long before2 = floorcast::testing::allocation_count();
  for (int k = 0; k < 10; ++k) EXPECT_EQ(driven.step(), robot::Cycle::Localized);
  EXPECT_EQ(floorcast::testing::allocation_count() - before2, 0);
  EXPECT_EQ(fbase.commands.size(), 10u);
}

}  // namespace
}  // namespace floorcast::replay

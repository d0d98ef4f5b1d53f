#include "floorcast/io_testing/fakes.hpp"

#include <gtest/gtest.h>

#include <array>
#include <thread>

namespace floorcast::io {
namespace {

TEST(FakeLink, BytesCrossAndClosingIsSeenByBothEnds) {
  testing::FakeLink link;
  const std::array<std::uint8_t, 3> out{128, 131, 7};
  link.a.write(out);
  std::array<std::uint8_t, 8> in{};
  ASSERT_EQ(link.b.read(in, core::TimePoint{}), 3u);
  EXPECT_EQ(in[0], 128);
  EXPECT_EQ(in[2], 7);
  EXPECT_EQ(link.b.read(in, core::TimePoint{}), 0u);
  link.a.close();
  EXPECT_THROW(link.b.read(in, core::TimePoint{}), StreamClosedError);
  EXPECT_THROW(link.b.write(out), StreamClosedError);
}

TEST(FakeClock, AdvancesOnlyWhenTold) {
  testing::FakeClock clock;
  EXPECT_EQ(clock.now(), core::TimePoint{});
  clock.advance(core::seconds(0.015));
  EXPECT_NEAR(core::to_seconds(clock.now()), 0.015, 1e-12);
  sleep_until(clock, clock.now() + core::seconds(100));  // returns at once
}

TEST(SteadyClock, ScaledClockRunsFaster) {
  SteadyClock fast(50.0);
  const core::TimePoint t0 = fast.now();
  std::this_thread::sleep_for(std::chrono::milliseconds(20));
  const double elapsed = core::to_seconds(fast.now() - t0);
  EXPECT_GT(elapsed, 0.9);  // >= 20 ms real at 50x; generous above for a loaded machine
  EXPECT_EQ(fast.real_duration(core::seconds(1.0)), std::chrono::milliseconds(20));
  EXPECT_THROW(SteadyClock(0.0), core::Error);
  EXPECT_THROW(SteadyClock(-1.0), core::Error);
}

TEST(SteadyClock, SleepUntilWaitsTheScaledTime) {
  SteadyClock fast(100.0);
  const auto real0 = std::chrono::steady_clock::now();
  sleep_until(fast, fast.now() + core::seconds(1.0));  // 10 ms real
  EXPECT_GE(std::chrono::steady_clock::now() - real0, std::chrono::milliseconds(9));
}

TEST(SteadyClock, TwoClocksOnOneEpochReadTheSameTime) {
  // floorcast-sim writes its epoch; floorcast run --epoch-ns builds its clock on it.
  const SteadyClock sim(20.0);
  const SteadyClock run(20.0, sim.epoch());
  EXPECT_EQ(run.epoch(), sim.epoch());
  const auto a = sim.now(), b = run.now(), c = sim.now();
  EXPECT_LE(a, b);
  EXPECT_LE(b, c);
  const SteadyClock late(20.0, sim.epoch() - std::chrono::seconds(1));
  EXPECT_GT(core::to_seconds(late.now()), 19.9);  // 1 s real before, at 20x
  EXPECT_THROW(SteadyClock(0.0, sim.epoch()), core::Error);
}

TEST(FakeScanSource, HandsOutInOrderIntoTheCallersStorage) {
  testing::FakeScanSource source;
  Scan s;
  s.push(0.0f, 1.0f, 10);
  s.sequence = 4;
  source.push(s);
  Scan out(360);
  ASSERT_TRUE(source.next(core::TimePoint{}, out));
  EXPECT_EQ(out.sequence, 4u);
  EXPECT_EQ(out.size(), 1u);
  EXPECT_FALSE(source.next(core::TimePoint{}, out));
}

TEST(DriveCommand, StopIsZero) {
  EXPECT_TRUE(DriveCommand::stop().is_stop());
  EXPECT_FALSE((DriveCommand{0.1, 0.0}).is_stop());
  Hazards h;
  EXPECT_FALSE(h.any_stop());
  h.cliff[2] = true;
  EXPECT_TRUE(h.any_stop());
}

}  // namespace
}  // namespace floorcast::io

// The driver against the simulated Roomba on a pty, in real time: every fault injection ends
// in the documented behaviour, and the motors are stopped on every way out.
#pragma GCC diagnostic ignored "-Wstringop-overflow"  // g++ 12 false positive, see oi_test.cpp
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <thread>

#include "floorcast/io/serial_port.hpp"
#include "floorcast/roomba/driver.hpp"
#include "floorcast/sim_roomba/pty_server.hpp"

namespace floorcast::sim_roomba {
namespace {

using roomba::Driver;
using roomba::DriverConfig;
using K = roomba::DriverEvent::Kind;
using namespace std::chrono_literals;

template <class P>
bool eventually(P pred, std::chrono::milliseconds timeout = 2000ms) {
  const auto end = std::chrono::steady_clock::now() + timeout;
  while (std::chrono::steady_clock::now() < end) {
    if (pred()) return true;
    std::this_thread::sleep_for(1ms);
  }
  return pred();
}

struct Fixture : ::testing::Test {
  io::SteadyClock clock;
  std::filesystem::path dir = std::filesystem::temp_directory_path() /
                              ("fc_roomba_" + std::to_string(::getpid()) + "_" +
                               ::testing::UnitTest::GetInstance()->current_test_info()->name());
  std::unique_ptr<PtyServer> sim;
  std::string link;

  void SetUp() override {
    std::filesystem::create_directories(dir);
    link = (dir / "roomba").string();
    sim = std::make_unique<PtyServer>(clock, link);
  }
  void TearDown() override {
    sim.reset();
    std::filesystem::remove_all(dir);
  }
  roomba::StreamFactory factory() {
    return [this] { return std::make_unique<io::SerialPort>(link, clock); };
  }
  std::unique_ptr<Driver> start(DriverConfig c = {}) {
    auto d = std::make_unique<Driver>(c, factory(), clock);
    EXPECT_TRUE(d->wait_ready(2000ms));
    return d;
  }
  bool has_event(const Driver& d, K k) {
    for (const auto& e : d.events())
      if (e.kind == k) return true;
    return false;
  }
  std::optional<core::TimePoint> stop_after(core::TimePoint t) {
    return sim->with_device([&](OiDevice& dev) { return dev.first_stop_at_or_after(t); });
  }
  double sim_right() {
    return sim->with_device([](OiDevice& dev) { return dev.right_mps(); });
  }
};

TEST_F(Fixture, ConnectsConfirmsSafeModeAndReportsState) {
  auto d = start();
  EXPECT_TRUE(eventually([&] { return d->poll().valid; }));
  const auto st = d->poll();
  EXPECT_EQ(st.oi_mode, 2);
  EXPECT_NEAR(st.battery.voltage_v, 16.0, 1e-9);
  EXPECT_NEAR(st.battery.fraction(), 2500.0 / 3000.0, 1e-9);
  EXPECT_TRUE(has_event(*d, K::initialising));
  EXPECT_TRUE(has_event(*d, K::mode_confirmed));
  // The OI saw Start before Safe and Stream.
  const auto cmds = sim->with_device([](OiDevice& dev) { return dev.commands(); });
  ASSERT_GE(cmds.size(), 3u);
  EXPECT_EQ(cmds[0].command.opcode, roomba::opcode::kStart);
}

TEST_F(Fixture, FullModeByOption) {
  DriverConfig c;
  c.mode = roomba::Mode::full;
  auto d = start(c);
  EXPECT_EQ(sim->with_device([](OiDevice& dev) { return dev.mode(); }), roomba::Mode::full);
}

TEST_F(Fixture, DrivesWithinTheLimitsAndOdometryFollows) {
  DriverConfig c;
  c.max_accel_mps2 = 2.0;
  auto d = start(c);
  const auto t0 = clock.now();
  for (int i = 0; i < 50; ++i) {  // 1 s at 20 ms, asking for more than the model can do
    d->drive({0.9, 0.0});
    std::this_thread::sleep_for(20ms);
  }
  d->drive(io::DriveCommand::stop());
  EXPECT_TRUE(eventually([&] { return sim_right() == 0.0; }));
  const auto cmds = sim->with_device([](OiDevice& dev) { return dev.commands(); });
  int peak = 0;
  double first_full = -1;
  for (const auto& r : cmds)
    if (r.command.opcode == roomba::opcode::kDriveDirect) {
      peak = std::max(peak, r.command.right_mmps());
      if (r.command.right_mmps() == 500 && first_full < 0) first_full = core::to_seconds(r.t - t0);
    }
  EXPECT_EQ(peak, 500);
  EXPECT_GE(first_full, 0.2);  // 0 -> 0.5 m/s at 2 m/s^2 takes 0.25 s
  std::this_thread::sleep_for(50ms);
  const auto truth = sim->with_device([](OiDevice& dev) { return dev.true_pose(); });
  const auto odo = d->poll().odometry;
  EXPECT_GT(truth.x, 0.3);
  EXPECT_NEAR(odo.x, truth.x, 0.005);
  EXPECT_NEAR(odo.theta, 0.0, 1e-3);
}

TEST_F(Fixture, TurnRateIsClampedAndCurvatureKept) {
  DriverConfig c;
  c.max_turn_rate_radps = 1.0;
  c.max_accel_mps2 = 10.0;
  auto d = start(c);
  for (int i = 0; i < 20; ++i) {
    d->drive({0.1, 5.0});
    std::this_thread::sleep_for(10ms);
  }
  const double r = sim_right();
  const double l = sim->with_device([](OiDevice& dev) { return dev.left_mps(); });
  EXPECT_NEAR((r - l) / 0.235, 1.0, 0.01);
  EXPECT_NEAR((r + l) / 2, 0.1, 0.002);
}

TEST_F(Fixture, BumpStopsTheWheelsWithinOneFrame) {
  auto d = start();
  // Up to speed first (the ramp takes 0.2 s; longer on a loaded machine).
  ASSERT_TRUE(eventually([&] {
    d->drive({0.2, 0.0});
    return sim_right() > 0.1;
  }));
  const auto t = clock.now();
  sim->with_device([](OiDevice& dev) { dev.set_bumps(true, false); });
  for (int i = 0; i < 10; ++i) {  // the caller keeps asking
    d->drive({0.2, 0.0});
    std::this_thread::sleep_for(5ms);
  }
  const auto stop = stop_after(t);
  ASSERT_TRUE(stop);
  EXPECT_LE(*stop - t, 30ms);  // one 15 ms frame, plus scheduling
  EXPECT_EQ(sim_right(), 0.0);
  EXPECT_TRUE(has_event(*d, K::hazard_stop));
  EXPECT_TRUE(d->poll().hazards.bump_left);
  // Cleared: it drives again while asked.
  sim->with_device([](OiDevice& dev) { dev.set_bumps(false, false); });
  EXPECT_TRUE(eventually([&] {
    d->drive({0.2, 0.0});
    return sim_right() > 0.0;
  }));
  EXPECT_TRUE(has_event(*d, K::hazard_cleared));
}

TEST_F(Fixture, CliffInSafeModeIsAPassiveDropAndSafeOnlyWhenAsked) {
  auto d = start();
  d->drive({0.1, 0.0});
  sim->with_device([](OiDevice& dev) { dev.set_cliff(1, true); });
  EXPECT_TRUE(eventually([&] { return has_event(*d, K::passive_drop); }));
  EXPECT_TRUE(has_event(*d, K::hazard_stop));
  EXPECT_FALSE(d->ready());
  sim->with_device([](OiDevice& dev) { dev.set_cliff(1, false); });
  std::this_thread::sleep_for(100ms);
  EXPECT_EQ(sim->with_device([](OiDevice& dev) { return dev.mode(); }), roomba::Mode::passive);
  d->request_safe();
  EXPECT_TRUE(d->wait_ready(1000ms));
  EXPECT_EQ(sim->with_device([](OiDevice& dev) { return dev.mode(); }), roomba::Mode::safe);
}

TEST_F(Fixture, InjectedPassiveDropIsReported) {
  auto d = start();
  sim->with_device([](OiDevice& dev) { dev.drop_to_passive(); });
  EXPECT_TRUE(eventually([&] { return has_event(*d, K::passive_drop); }));
  EXPECT_EQ(d->poll().oi_mode, 1);
  d->request_safe();
  EXPECT_TRUE(d->wait_ready(1000ms));
}

TEST_F(Fixture, APassiveDropSurvivesAReconnect) {
  auto d = start();
  sim->with_device([](OiDevice& dev) { dev.drop_to_passive(); });
  EXPECT_TRUE(eventually([&] { return has_event(*d, K::passive_drop); }));
  sim->kill_port(100ms);
  EXPECT_TRUE(
      eventually([&] { return has_event(*d, K::port_closed) || has_event(*d, K::stream_silent); }));
  EXPECT_TRUE(eventually(
      [&] {
        int n = 0;
        for (const auto& e : d->events()) n += e.kind == K::initialising;
        return n == 2 && d->poll().valid;
      },
      3000ms));
  std::this_thread::sleep_for(100ms);
  EXPECT_FALSE(d->ready());
  EXPECT_EQ(sim->with_device([](OiDevice& dev) { return dev.mode(); }), roomba::Mode::passive);
  d->request_safe();
  EXPECT_TRUE(d->wait_ready(1000ms));
}

TEST_F(Fixture, WatchdogStopsWithin100msOfItsTime) {
  auto d = start();  // watchdog 500 ms
  d->drive({0.2, 0.0});
  const auto t = clock.now();
  EXPECT_TRUE(eventually([&] { return sim_right() > 0.0; }));
  const auto moving = clock.now();
  EXPECT_TRUE(eventually([&] { return sim_right() == 0.0; }, 1500ms));
  const auto stop = stop_after(moving);
  ASSERT_TRUE(stop);
  EXPECT_GE(*stop - t, 500ms);
  EXPECT_LE(*stop - t, 600ms);
  EXPECT_TRUE(has_event(*d, K::watchdog_stop));
}

TEST_F(Fixture, ExceptionInTheCallerStopsTheMotorsWithin100ms) {
  core::TimePoint thrown{};
  try {
    auto d = start();
    ASSERT_TRUE(eventually([&] {
      d->drive({0.2, 0.0});
      return sim_right() > 0.1;
    }));
    thrown = clock.now();
    throw std::runtime_error("the caller failed");
  } catch (const std::runtime_error&) {
  }
  // The simulator's clock stamps what it read, so waiting here for it to read costs nothing.
  EXPECT_TRUE(eventually([&] { return stop_after(thrown).has_value(); }, 500ms));
  const auto stop = stop_after(thrown);
  ASSERT_TRUE(stop);
  EXPECT_LE(*stop - thrown, 100ms);
  EXPECT_EQ(sim_right(), 0.0);
  EXPECT_EQ(sim->with_device([](OiDevice& dev) { return dev.mode(); }), roomba::Mode::passive);
}

TEST_F(Fixture, ReconnectsAfterThePortVanished) {
  auto d = start();
  sim->kill_port(300ms);
  EXPECT_TRUE(
      eventually([&] { return has_event(*d, K::port_closed) || has_event(*d, K::stream_silent); }));
  EXPECT_FALSE(d->poll().valid);
  EXPECT_TRUE(eventually([&] { return d->ready() && d->poll().valid; }, 3000ms));
  int confirmed = 0, opening = 0;
  for (const auto& e : d->events()) {
    confirmed += e.kind == K::mode_confirmed;
    opening += e.kind == K::opening;
  }
  EXPECT_EQ(confirmed, 2);
  EXPECT_GE(opening, 2);
  d->drive({0.1, 0.0});
  EXPECT_TRUE(eventually([&] { return sim_right() > 0.0; }));
}

TEST_F(Fixture, SilentStreamStopsAndReconnects) {
  auto d = start();
  d->drive({0.1, 0.0});
  EXPECT_TRUE(eventually([&] { return sim_right() > 0.0; }));
  sim->with_device([&](OiDevice& dev) { dev.stall_until(clock.now() + core::seconds(0.4)); });
  EXPECT_TRUE(eventually([&] { return has_event(*d, K::stream_silent); }));
  EXPECT_TRUE(eventually([&] { return has_event(*d, K::mode_confirmed) && d->ready(); }, 3000ms));
  int confirmed = 0;
  for (const auto& e : d->events()) confirmed += e.kind == K::mode_confirmed;
  EXPECT_EQ(confirmed, 2);
}

TEST_F(Fixture, LowBatteryThatSilencesTheOiIsReported) {
  auto d = start();
  sim->with_device([&](OiDevice& dev) { dev.set_battery(11800, 90, 3000); });
  EXPECT_TRUE(eventually([&] { return has_event(*d, K::low_battery); }));
  sim->with_device([&](OiDevice& dev) { dev.stall_until(clock.now() + core::seconds(10)); });
  EXPECT_TRUE(eventually([&] { return has_event(*d, K::stream_silent); }));
  int low = 0;
  for (const auto& e : d->events())
    if (e.kind == K::low_battery) {
      ++low;
      EXPECT_NE(e.detail.find("V"), std::string::npos);
    }
  EXPECT_GE(low, 2);  // when it fell, and when the OI went silent
}

TEST_F(Fixture, GarbageAndChecksumErrorsCostOnlyTheirFrames) {
  auto d = start();
  sim->with_device([](OiDevice& dev) {
    dev.inject_garbage(100);
    dev.inject_bad_checksums(3);
  });
  std::this_thread::sleep_for(200ms);
  EXPECT_EQ(d->stream_stats().bad_checksum, 3u);
  EXPECT_TRUE(d->ready());
  EXPECT_FALSE(has_event(*d, K::stream_silent));
}

TEST_F(Fixture, QueryListFallbackWhenTheStreamNeverComes) {
  sim->with_device([](OiDevice& dev) { dev.ignore_stream(true); });
  Driver d({}, factory(), clock);
  EXPECT_TRUE(d.wait_ready(3000ms));
  EXPECT_TRUE(has_event(d, K::query_fallback));
  EXPECT_TRUE(d.poll().valid);
  d.drive({0.1, 0.0});
  EXPECT_TRUE(eventually([&] { return sim_right() > 0.0; }));
}

TEST_F(Fixture, NoPortIsReportedWithBackOff) {
  DriverConfig c;
  Driver d(
      c, []() -> std::unique_ptr<io::ByteStream> { core::fail("/dev/roomba: no such file"); },
      clock);
  std::this_thread::sleep_for(400ms);
  int failed = 0;
  std::vector<core::TimePoint> at;
  for (const auto& e : d.events())
    if (e.kind == K::open_failed) {
      ++failed;
      at.push_back(e.t);
    }
  EXPECT_GE(failed, 2);
  EXPECT_LE(failed, 4);  // 0, 100, 300 ms: doubling
  if (at.size() >= 3) {
    EXPECT_GT(at[2] - at[1], at[1] - at[0]);
  }
  EXPECT_FALSE(d.poll().valid);
}

TEST_F(Fixture, BeepSendsSongAndPlay) {
  auto d = start();
  const std::array<roomba::Note, 2> notes{roomba::Note{72, 8}, roomba::Note{76, 8}};
  d->beep(notes);
  EXPECT_TRUE(eventually([&] {
    const auto cmds = sim->with_device([](OiDevice& dev) { return dev.commands(); });
    bool song = false, play = false;
    for (const auto& r : cmds) {
      song |= r.command.opcode == roomba::opcode::kSong && r.command.data.size() == 6;
      play |= r.command.opcode == roomba::opcode::kPlay;
    }
    return song && play;
  }));
}

}  // namespace
}  // namespace floorcast::sim_roomba

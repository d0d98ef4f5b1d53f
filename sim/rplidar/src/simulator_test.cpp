// The lidar driver on a pseudo-terminal against the simulator: the bytes that are tested are
// the bytes a real A1 sends (timing included).
#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <numbers>
#include <thread>

#include "floorcast/core/error.hpp"
#include "floorcast/io/serial_port.hpp"
#include "floorcast/lidar/driver.hpp"
#include "floorcast/lidar/reconnecting.hpp"
#include "floorcast/sim_rplidar/pty_server.hpp"

namespace floorcast::sim_rplidar {
namespace {

using namespace std::chrono_literals;

// A 6 m x 4 m room with the LIDAR at (2, 1) facing +y.
struct Bench {
  io::SteadyClock clock;
  RectangleRoom room{0, 0, 6, 4};
  PtyServer server;
  explicit Bench(SimOptions o = {}) : server(clock, room, {2.0, 1.0, std::numbers::pi / 2}, o) {}
  lidar::DriverOptions driver_options() {
    lidar::DriverOptions d;
    d.reset_settle = 50ms;
    return d;
  }
};

// The range the room gives at LIDAR-frame bearing b from the bench's pose.
double expected_range(double bearing) {
  RectangleRoom room{0, 0, 6, 4};
  return room.range_m({2.0, 1.0}, std::numbers::pi / 2 + bearing);
}

TEST(RplidarSimulator, InfoAndHealthOnAPty) {
  Bench b;
  io::SerialPort port(b.server.port(), b.clock);
  EXPECT_FALSE(port.has_modem_lines());
  lidar::RplidarDriver d(port, b.clock, b.driver_options());
  const auto info = d.get_info();
  EXPECT_EQ(info, SimOptions::default_info());
  EXPECT_EQ(d.get_health(), (lidar::Health{lidar::HealthStatus::Good, 0}));
}

TEST(RplidarSimulator, RevolutionsAtFiveAndAHalfHertzSeeTheRoom) {
  Bench b;
  io::SerialPort port(b.server.port(), b.clock);
  lidar::RplidarDriver d(port, b.clock, b.driver_options());
  io::Scan s;
  ASSERT_TRUE(d.next(b.clock.now() + 2s, s));  // the first revolution after SCAN
  const core::TimePoint t0 = s.stamp;
  for (int i = 0; i < 5; ++i) {
    ASSERT_TRUE(d.next(b.clock.now() + 1s, s));
    EXPECT_EQ(s.size(), 360u);
    for (std::size_t k = 0; k < s.size(); k += 7)
      EXPECT_NEAR(s.range_m[k], expected_range(s.bearing_rad[k]), 0.001) << "beam " << k;
  }
  const double hz = 5.0 / core::to_seconds(s.stamp - t0);
  EXPECT_NEAR(hz, 5.5, 0.4);
  EXPECT_EQ(d.parser().dropped_bytes(), 0u);
}

TEST(RplidarSimulator, BrokenNodesAndNoReturnsAreSurvived) {
  SimOptions o;
  o.broken_node_probability = 0.02;
  o.no_return_probability = 0.1;
  o.noise_sigma_m = 0.01;
  Bench b(o);
  io::SerialPort port(b.server.port(), b.clock);
  lidar::RplidarDriver d(port, b.clock, b.driver_options());
  io::Scan s;
  std::size_t beams = 0, none = 0;
  for (int i = 0; i < 4; ++i) {
    ASSERT_TRUE(d.next(b.clock.now() + 2s, s));
    beams += s.size();
    EXPECT_LE(s.size(), 360u);  // never two revolutions run into one
    none += std::size_t(std::count(s.range_m.begin(), s.range_m.end(), 0.0f));
  }
  EXPECT_GT(d.parser().dropped_bytes(), 0u);
  EXPECT_GT(b.server.simulator().stats().broken_nodes, 0u);
  EXPECT_NEAR(double(none) / double(beams), 0.1, 0.05);
  EXPECT_GT(beams, 4u * 330);  // a broken node costs itself and rarely a neighbour
}

TEST(RplidarSimulator, AHealthErrorIsResetAndScanningGoesOn) {
  Bench b;
  b.server.simulator().inject_health_error(0x8005);
  io::SerialPort port(b.server.port(), b.clock);
  std::vector<std::string> said;
  auto o = b.driver_options();
  o.report = [&](const std::string& s) { said.push_back(s); };
  lidar::RplidarDriver d(port, b.clock, o);
  io::Scan s;
  ASSERT_TRUE(d.next(b.clock.now() + 2s, s));
  EXPECT_EQ(b.server.simulator().stats().resets, 1u);
  ASSERT_FALSE(said.empty());
  EXPECT_NE(said[0].find("code 0x8005"), std::string::npos);
}

TEST(RplidarSimulator, AProtectionStopWhileScanningIsResetAndScanningGoesOn) {
  Bench b;
  io::SerialPort port(b.server.port(), b.clock);
  std::vector<std::string> said;
  auto o = b.driver_options();
  o.scan_silence = 400ms;
  o.report = [&](const std::string& s) { said.push_back(s); };
  lidar::RplidarDriver d(port, b.clock, o);
  io::Scan s;
  ASSERT_TRUE(d.next(b.clock.now() + 2s, s));
  b.server.simulator().inject_health_error(0x8005);  // the device stops sending nodes
  bool again = false;
  const core::TimePoint give_up = b.clock.now() + 5s;
  while (!again && b.clock.now() < give_up) again = d.next(b.clock.now() + 200ms, s);
  ASSERT_TRUE(again);
  EXPECT_EQ(b.server.simulator().stats().resets, 1u);
  ASSERT_GE(said.size(), 2u);
  EXPECT_NE(said[0].find("restarting the scan"), std::string::npos) << said[0];
  EXPECT_NE(said[1].find("code 0x8005; resetting"), std::string::npos) << said[1];
}

TEST(RplidarSimulator, StopEndsTheScan) {
  Bench b;
  io::SerialPort port(b.server.port(), b.clock);
  lidar::RplidarDriver d(port, b.clock, b.driver_options());
  io::Scan s;
  ASSERT_TRUE(d.next(b.clock.now() + 2s, s));
  EXPECT_TRUE(b.server.simulator().scanning());
  d.stop();
  std::this_thread::sleep_for(20ms);
  EXPECT_FALSE(b.server.simulator().scanning());
  EXPECT_EQ(d.get_health().status, lidar::HealthStatus::Good);  // the line is clean again
}

TEST(RplidarSimulator, AVanishedDeviceIsAStreamClosedError) {
  Bench b;
  io::SerialPort port(b.server.port(), b.clock);
  lidar::RplidarDriver d(port, b.clock, b.driver_options());
  io::Scan s;
  ASSERT_TRUE(d.next(b.clock.now() + 2s, s));
  b.server.close_port();
  EXPECT_THROW(
      {
        while (d.next(b.clock.now() + 1s, s)) {
        }
      },
      io::StreamClosedError);
}

TEST(RplidarSimulator, ASilentMotorSendsNoRevolutionsUntilItTurnsAgain) {
  Bench b;
  io::SerialPort port(b.server.port(), b.clock);
  lidar::RplidarDriver d(port, b.clock, b.driver_options());
  io::Scan s;
  ASSERT_TRUE(d.next(b.clock.now() + 2s, s));
  b.server.simulator().set_silent(true);
  std::this_thread::sleep_for(50ms);
  (void)d.next(b.clock.now() + 300ms, s);  // the revolution in flight, if any
  const auto revolutions = b.server.simulator().stats().revolutions;
  EXPECT_FALSE(d.next(b.clock.now() + 600ms, s));
  EXPECT_EQ(b.server.simulator().stats().revolutions, revolutions);
  b.server.simulator().set_silent(false);
  ASSERT_TRUE(d.next(b.clock.now() + 2s, s));  // may hold the nodes sent before the stall
  ASSERT_TRUE(d.next(b.clock.now() + 1s, s));
  EXPECT_EQ(s.size(), 360u);
  EXPECT_GT(b.server.simulator().stats().revolutions, revolutions);
}

TEST(ReconnectingLidar, AVanishedPortIsReopenedWithBackOffAndScanningResumes) {
  // The port is a symbolic link that follows the device, as /dev/rplidar does (udev).
  const std::string link =
      (std::filesystem::temp_directory_path() / ("floorcast-rplidar-" + std::to_string(::getpid())))
          .string();
  io::SteadyClock clock;
  RectangleRoom room{0, 0, 6, 4};
  PtyServer server(clock, room, {2.0, 1.0, std::numbers::pi / 2}, {}, link);
  std::vector<std::string> said;
  lidar::DriverOptions dopt;
  dopt.reset_settle = 50ms;
  dopt.report = [&](const std::string& s) { said.push_back(s); };
  lidar::ReconnectOptions ropt;
  ropt.backoff_min = 50ms;
  ropt.backoff_max = 400ms;
  ropt.report_interval = 1s;
  ropt.port_name = link;
  int opened = 0;
  lidar::ReconnectingLidar lidar(
      [&] {
        ++opened;
        return lidar::LidarPort{std::make_unique<io::SerialPort>(link, clock), {}};
      },
      clock, dopt, ropt);
  EXPECT_EQ(lidar.connect().model, 0x18);
  io::Scan s;
  auto scan_within = [&](core::Duration d) {
    const auto until = clock.now() + d;
    while (clock.now() < until)
      if (lidar.next(std::min(until, clock.now() + 200ms), s)) return true;
    return false;
  };
  ASSERT_TRUE(scan_within(3s));
  server.close_port();  // the cable pulled: the master closes, the link dangles
  EXPECT_FALSE(scan_within(2s));
  EXPECT_FALSE(lidar.connected());
  const int attempts = opened - 1;
  // 2 s of 50, 100, 200, 400, 400, ... ms: a handful of tries, not a busy loop.
  EXPECT_GE(attempts, 4);
  EXPECT_LE(attempts, 10);
  server.revive();  // plugged in again: a new pty behind the same link
  ASSERT_TRUE(scan_within(5s));
  EXPECT_EQ(lidar.reconnects(), 1);
  EXPECT_EQ(s.size(), 360u);
  EXPECT_TRUE(server.simulator().scanning());
  EXPECT_EQ(server.simulator().stats().resets, 1u);  // the start sequence ran again
  // Every step said once; the failed attempts rate-limited (first, then once a second).
  auto count = [&](const std::string& what) {
    return std::count_if(said.begin(), said.end(),
                         [&](const std::string& m) { return m.find(what) != std::string::npos; });
  };
  EXPECT_EQ(count("lost ("), 1) << said.front();
  EXPECT_EQ(count("not back yet"), 1);
  EXPECT_GE(count("still gone after"), 1);
  EXPECT_LE(count("still gone after"), 3);
  EXPECT_EQ(count("port open again"), 1);
  EXPECT_EQ(count("scanning again"), 1);
  std::filesystem::remove(link);
}

TEST(RectangleRoom, RangesToTheWalls) {
  RectangleRoom room{0, 0, 6, 4};
  EXPECT_DOUBLE_EQ(room.range_m({2, 1}, 0.0), 4.0);
  EXPECT_DOUBLE_EQ(room.range_m({2, 1}, std::numbers::pi / 2), 3.0);
  EXPECT_NEAR(room.range_m({2, 1}, std::numbers::pi), 2.0, 1e-12);
  EXPECT_DOUBLE_EQ(room.range_m({7, 1}, 0.0), 0.0);
  EXPECT_THROW(RectangleRoom(0, 0, 0, 1), core::Error);
}

TEST(SimOptions, RefusesWhatTheLineCannotCarry) {
  SimOptions o;
  o.nodes_per_revolution = 1000;
  EXPECT_THROW(o.validate(), core::Error);
  o.limit_to_line_rate = false;  // a pty has no baud rate (the world simulator)
  EXPECT_NO_THROW(o.validate());
  o = {};
  o.noise_sigma_m = -1;
  EXPECT_THROW(o.validate(), core::Error);
}

}  // namespace
}  // namespace floorcast::sim_rplidar

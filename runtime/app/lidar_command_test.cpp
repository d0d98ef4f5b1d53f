// `floorcast lidar` and `lidar-bridge` run as processes, against the RPLIDAR simulator serving a
// pseudo-terminal from this test (issue 10: "on ptys against the simulators: every command").
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <atomic>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <sstream>
#include <thread>

#include "floorcast/io/serial_port.hpp"
#include "floorcast/lidar/udp_receiver.hpp"
#include "floorcast/lidar/udp_scan.hpp"
#include "floorcast/sim_rplidar/pty_server.hpp"
#include "floorcast/testing/testing.hpp"

namespace floorcast {
namespace {

using namespace std::chrono_literals;

using CliRun = testing::CommandResult;

CliRun run(const std::string& exe, const std::string& args, const testing::TempDir& dir) {
  return testing::run_command(exe, args, dir);
}

// The simulated A1 in a 6 m x 4 m room at (2, 1), heading +y, served on a pty by a thread.
struct SimulatedLidar {
  io::SteadyClock clock;
  sim_rplidar::RectangleRoom room{0, 0, 6, 4};
  sim_rplidar::PtyServer server{clock, room, {2.0, 1.0, std::numbers::pi / 2}};
  std::string port() const { return server.port(); }
};

TEST(LidarCommand, InfoAndHealth) {
  SimulatedLidar lidar;
  testing::TempDir dir;
  auto r = run(FLOORCAST_EXE, "lidar --port " + lidar.port() + " info", dir);
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.out.find("model: 24\nfirmware: 1.29\nhardware: 7\nserial: 101112"), std::string::npos)
      << r.out;
  r = run(FLOORCAST_EXE, "lidar --port " + lidar.port() + " health", dir);
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(r.out, "status: good\nerror_code: 0x0000\n");
  lidar.server.simulator().inject_health_error(0x8005);
  r = run(FLOORCAST_EXE, "lidar --port " + lidar.port() + " health", dir);
  EXPECT_EQ(r.code, 1);
  EXPECT_NE(r.out.find("status: error\nerror_code: 0x8005"), std::string::npos) << r.out;
  EXPECT_NE(r.err.find("floorcast: lidar health: error 0x8005"), std::string::npos) << r.err;
}

TEST(LidarCommand, ScanWritesCsvAndPng) {
  SimulatedLidar lidar;
  testing::TempDir dir;
  const auto csv = dir / "scan.csv", png = dir / "scan.png";
  const auto r = run(FLOORCAST_EXE,
                     "lidar --port " + lidar.port() + " scan --count 3 --out " + csv.string() +
                         " --png " + png.string(),
                     dir);
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.out.find("scan 2: sequence 3, 360 beams"), std::string::npos) << r.out;
  std::ifstream in(csv);
  std::string line;
  std::getline(in, line);
  EXPECT_EQ(line, "scan,angle_deg,range_m,quality");
  std::size_t rows = 0, last_scan = 0;
  bool saw_front_wall = false;
  while (std::getline(in, line)) {
    ++rows;
    std::stringstream ss(line);
    std::string f[4];
    for (auto& x : f) std::getline(ss, x, ',');
    last_scan = std::stoul(f[0]);
    // Straight ahead of the LIDAR (bearing ~0, heading +y): the wall at y = 4, 3 m away.
    if (std::abs(std::stod(f[1])) < 0.5) {
      EXPECT_NEAR(std::stod(f[2]), 3.0, 0.01) << line;
      saw_front_wall = true;
    }
  }
  EXPECT_EQ(rows, 3u * 360);
  EXPECT_EQ(last_scan, 2u);
  EXPECT_TRUE(saw_front_wall);
  const std::string bytes = testing::read_text(png);
  ASSERT_GT(bytes.size(), 8u);
  EXPECT_EQ(bytes.substr(1, 3), "PNG");
  EXPECT_FALSE(lidar.server.simulator().scanning());  // the command stopped the scan on its way out
}

TEST(LidarCommand, ScanRecoversFromAHealthError) {
  SimulatedLidar lidar;
  lidar.server.simulator().inject_health_error(0x8005);
  testing::TempDir dir;
  const auto r = run(FLOORCAST_EXE, "lidar --port " + lidar.port() + " scan --count 1", dir);
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.err.find("health: error, code 0x8005; resetting"), std::string::npos) << r.err;
  EXPECT_EQ(lidar.server.simulator().stats().resets, 1u);
}

TEST(LidarCommand, AMissingPortIsOneLineAndExit1) {
  testing::TempDir dir;
  const auto r = run(FLOORCAST_EXE, "lidar --port /dev/does-not-exist info", dir);
  EXPECT_EQ(r.code, 1);
  EXPECT_EQ(r.err, "floorcast: /dev/does-not-exist: cannot open: No such file or directory\n");
  const auto both = run(FLOORCAST_EXE, "lidar info", dir);
  EXPECT_EQ(both.code, 1);
  EXPECT_NE(both.err.find("exactly one of --port and --udp"), std::string::npos);
}

TEST(LidarBridge, SendsEachRevolutionOverUdp) {
  SimulatedLidar lidar;
  io::SteadyClock clock;
  lidar::ReceiverOptions o;
  o.bind = io::UdpEndpoint::loopback(0);
  lidar::UdpScanReceiver rx(clock, o);
  testing::TempDir dir;
  CliRun r{};
  std::thread bridge([&] {
    r = run(LIDAR_BRIDGE_EXE,
            "--port " + lidar.port() + " --to " + rx.local().to_string() + " --count 3 --quiet",
            dir);
  });
  io::Scan s;
  int got = 0;
  for (int i = 0; i < 3 && rx.next(clock.now() + 5s, s); ++i) {
    ++got;
    EXPECT_EQ(s.size(), 360u);
  }
  bridge.join();
  EXPECT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(got, 3);
  EXPECT_NE(r.err.find("sent 3 revolutions in 9 datagrams"), std::string::npos) << r.err;
  EXPECT_EQ(rx.stats().bad_crc + rx.stats().foreign + rx.stats().bad_size, 0u);
}

TEST(LidarBridge, KeepsRunningWhileThePortIsGoneAndSendsAgainOnceItIsBack) {
  testing::TempDir dir;
  io::SteadyClock clock;
  sim_rplidar::RectangleRoom room{0, 0, 6, 4};
  const std::string link = (dir / "rplidar").string();  // a udev-style link to the pty
  sim_rplidar::PtyServer server(clock, room, {2.0, 1.0, std::numbers::pi / 2}, {}, link);
  lidar::ReceiverOptions o;
  o.bind = io::UdpEndpoint::loopback(0);
  lidar::UdpScanReceiver rx(clock, o);
  CliRun r{};
  std::thread bridge([&] {
    r = run(LIDAR_BRIDGE_EXE,
            "--port " + link + " --to " + rx.local().to_string() + " --count 6 --quiet", dir);
  });
  io::Scan s;
  int before = 0, after = 0;
  for (; before < 3 && rx.next(clock.now() + 5s, s); ++before) {
  }
  server.close_port();
  std::this_thread::sleep_for(1500ms);
  while (rx.next(clock.now() + 100ms, s)) {  // what was in flight
  }
  server.revive();
  for (; after < 3 && rx.next(clock.now() + 10s, s); ++after) EXPECT_EQ(s.size(), 360u);
  bridge.join();
  EXPECT_EQ(before, 3);
  EXPECT_EQ(after, 3);
  EXPECT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.err.find("lidar-bridge: RPLIDAR on " + link + " lost ("), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("not back yet"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("port open again"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("scanning again"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("sent 6 revolutions"), std::string::npos) << r.err;
}

TEST(LidarCommand, ScanOverUdp) {
  // A free port: bind an ephemeral one, note it, let it go for the command to bind.
  std::uint16_t port = 0;
  {
    io::UdpSocket probe;
    port = probe.local().port;
  }
  std::atomic<bool> done{false};
  std::thread sender([&] {
    io::UdpSocket tx;
    io::SteadyClock clock;
    io::Scan scan(360);
    for (int i = 0; i < 360; ++i) scan.push(float(i) * 0.0174f - 3.1f, 2.5f, 47);
    std::array<std::uint8_t, lidar::kMaxDatagramSize> buf{};
    for (std::uint32_t seq = 1; !done; ++seq) {
      lidar::encode_scan(
          scan, 9, seq, clock.now().time_since_epoch().count(), buf,
          [&](std::span<const std::uint8_t> d) { tx.send_to(d, io::UdpEndpoint::loopback(port)); });
      std::this_thread::sleep_for(50ms);
    }
  });
  testing::TempDir dir;
  const auto csv = dir / "udp.csv";
  const auto r =
      run(FLOORCAST_EXE,
          "lidar --udp 127.0.0.1:" + std::to_string(port) + " scan --count 2 --out " + csv.string(),
          dir);
  done = true;
  sender.join();
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.out.find("scan 1: sequence"), std::string::npos) << r.out;
  const std::string text = testing::read_text(csv);
  EXPECT_EQ(std::count(text.begin(), text.end(), '\n'), 1 + 2 * 360);
  EXPECT_NE(text.find("0,-177.6169,2.5000,47\n"), std::string::npos) << text.substr(0, 200);
}

}  // namespace
}  // namespace floorcast

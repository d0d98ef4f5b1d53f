// `floorcast run` as a process: the simulated Roomba on a pty (sim_roomba::PtyServer) and scans
// of a synthetic room sent over UDP on loopback, as lidar-bridge sends them. The robot starts
// at a pose, holds still without a goal, and SIGTERM ends it: exit 0, the wheels stopped, the
// state saved, the estimate and events written. A missing device is an error at the start.
#include <fcntl.h>
#include <gtest/gtest.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>

#include <algorithm>
#include <array>
#include <atomic>
#include <cmath>
#include <numbers>
#include <sstream>
#include <thread>

#include "floorcast/artifacts/navmesh.hpp"
#include "floorcast/io/clock.hpp"
#include "floorcast/io/udp_socket.hpp"
#include "floorcast/lidar/udp_scan.hpp"
#include "floorcast/mcl_testing/test_table.hpp"
#include "floorcast/nav_testing/fixtures.hpp"
#include "floorcast/replay_testing/table_file.hpp"
#include "floorcast/robot/state_file.hpp"
#include "floorcast/sim_roomba/pty_server.hpp"
#include "floorcast/testing/testing.hpp"

extern char** environ;

namespace fc = floorcast;

namespace {

// A 6 x 4 m room with a box, its table, mesh and building.yaml.
struct Room {
  fc::testing::TempDir dir;
  fc::mcl::testing::SyntheticGrid grid{40, 60, 0.1};
  Room() {
    grid.border();
    grid.box(28, 20, 32, 24);
    std::filesystem::create_directories(dir / "floors/00");
    const fc::mcl::testing::InMemoryTable t(grid, 360, 12.0);
    fc::replay::testing::write_table_file(dir / "floors/00/rays.h5", t);
    fc::artifacts::write_navmesh_file(
        dir / "floors/00/navmesh.h5",
        fc::nav_testing::grid_mesh(27, 17, 0.2, {{7, 11, 11, 15}}, {0.3, 0.3}, 1, 0),
        {"test", std::string(64, '0'), "run_command_test"});
    fc::testing::write_text(dir / "plan.png", "png");
    fc::testing::write_text(dir / "building.yaml", R"(format_version: 1
name: one room
modules:
  - id: 0
    plan: plan.png
    floor: 0
    building_offset_m: [0, 0]
)");
  }
};

// Sends the scan seen from `pose` every 200 ms until stopped.
class ScanSender {
 public:
  ScanSender(const fc::mcl::testing::SyntheticGrid& g, fc::core::Pose2 pose, std::uint16_t port)
      : scan_(360), to_(fc::io::UdpEndpoint::loopback(port)) {
    const auto dda = fc::mcl::testing::exact_caster(g, 12.0);
    for (int i = 0; i < 360; ++i) {
      const double b = i * std::numbers::pi / 180;
      const double r = dda.range_m(pose.position(), pose.theta + b);
      scan_.push(float(b), float(r >= 12.0 ? 0.0 : r), 40);
    }
    thread_ = std::thread([this] { run(); });
  }
  ~ScanSender() {
    stop_ = true;
    thread_.join();
  }

 private:
  void run() {
    fc::io::UdpSocket socket;
    std::array<std::uint8_t, fc::lidar::kMaxDatagramSize> buffer{};
    std::uint32_t sequence = 0;
    while (!stop_) {
      const auto ns = std::chrono::duration_cast<std::chrono::nanoseconds>(
                          std::chrono::steady_clock::now().time_since_epoch())
                          .count();
      fc::lidar::encode_scan(scan_, 1, ++sequence, ns, buffer,
                             [&](std::span<const std::uint8_t> d) { socket.send_to(d, to_); });
      std::this_thread::sleep_for(std::chrono::milliseconds(200));
    }
  }
  fc::io::Scan scan_;
  fc::io::UdpEndpoint to_;
  std::atomic<bool> stop_{false};
  std::thread thread_;
};

std::uint16_t free_udp_port() {
  fc::io::UdpSocket s;
  return s.local().port;
}

pid_t spawn(const std::vector<std::string>& args, const std::filesystem::path& err) {
  std::vector<char*> argv;
  for (const auto& a : args) argv.push_back(const_cast<char*>(a.c_str()));
  argv.push_back(nullptr);
  posix_spawn_file_actions_t fa;
  posix_spawn_file_actions_init(&fa);
  posix_spawn_file_actions_addopen(&fa, 2, err.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  pid_t pid = -1;
  const int rc = posix_spawn(&pid, argv[0], &fa, nullptr, argv.data(), environ);
  posix_spawn_file_actions_destroy(&fa);
  return rc == 0 ? pid : -1;
}

TEST(RunCommand, RunsOnTheSimulatorsAndStopsCleanlyOnSigterm) {
  Room room;
  fc::io::SteadyClock clock;
  fc::sim_roomba::PtyServer roomba(clock);
  const std::uint16_t port = free_udp_port();
  ScanSender sender(room.grid, {2.0, 1.5, 0.3}, port);
  const auto d = room.dir.path();
  const pid_t pid = spawn({FLOORCAST_EXE, "run",
                           "--floors",    (d / "floors").string(),
                           "--building",  (d / "building.yaml").string(),
                           "--roomba",    roomba.port(),
                           "--lidar",     "udp://127.0.0.1:" + std::to_string(port),
                           "--start",     "0:2.05,1.45,0.3",
                           "--state",     (d / "state").string(),
                           "--estimate",  (d / "estimate.csv").string(),
                           "--events",    (d / "events.csv").string(),
                           "--record",    (d / "run.flog").string(),
                           "--quiet"},
                          d / "stderr");
  ASSERT_GT(pid, 0);
  std::this_thread::sleep_for(std::chrono::seconds(4));
  ASSERT_EQ(kill(pid, SIGTERM), 0);
  int status = 0;
  ASSERT_EQ(waitpid(pid, &status, 0), pid);
  const std::string err = fc::testing::read_text(d / "stderr");
  ASSERT_TRUE(WIFEXITED(status)) << err;
  EXPECT_EQ(WEXITSTATUS(status), 0) << err;
  // The wheels were left stopped.
  const auto wheels = roomba.with_device(
      [](fc::sim_roomba::OiDevice& dev) { return std::pair(dev.left_mps(), dev.right_mps()); });
  EXPECT_EQ(wheels.first, 0.0);
  EXPECT_EQ(wheels.second, 0.0);
  // The state: where the scans say the robot is.
  const auto s = fc::robot::read_state_file(d / "state");
  EXPECT_EQ(s.module, 0);
  EXPECT_NEAR(s.pose.x, 2.0, 0.1) << err;
  EXPECT_NEAR(s.pose.y, 1.5, 0.1) << err;
  const std::string est = fc::testing::read_text(d / "estimate.csv");
  EXPECT_EQ(est.rfind("t,module,x,y,theta\n", 0), 0u);
  EXPECT_GT(std::count(est.begin(), est.end(), '\n'), 20) << "a row per cycle at 10 Hz";
  EXPECT_TRUE(std::filesystem::exists(d / "events.csv"));
  EXPECT_TRUE(std::filesystem::exists(d / "run.flog"));
}

TEST(RunCommand, AMissingDeviceIsAnErrorAtTheStart) {
  Room room;
  const auto d = room.dir.path();
  const auto r = fc::testing::run_command(
      FLOORCAST_EXE,
      "run --floors " + (d / "floors").string() + " --building " + (d / "building.yaml").string() +
          " --roomba /dev/floorcast-no-such-port --lidar udp://127.0.0.1:1 --start 0:2,1.5,0",
      room.dir);
  EXPECT_EQ(r.code, 1);
  EXPECT_NE(r.err.find("no such device"), std::string::npos) << r.err;
}

// `--set` takes units of the key's kind on run.* and localization keys alike (issue 14); a
// wrong kind is refused naming the key and the value, before any device is opened (the port
// named here does not exist: the error must be the override's).
TEST(RunCommand, SetOverridesTakeUnitsAndAWrongKindIsRefusedFirst) {
  Room room;
  const auto d = room.dir.path();
  const std::string base = "run --floors " + (d / "floors").string() + " --building " +
                           (d / "building.yaml").string() +
                           " --roomba /dev/floorcast-no-such-port --lidar udp://127.0.0.1:1 "
                           "--start 0:2,1.5,0";
  for (const auto& [set, says] :
       {std::pair{"run.jump_m=30deg", "--set run.jump_m: '30deg' is an angle"},
        {"run.period_s=2m", "--set run.period_s: '2m' is a length"},
        {"sensor.max_range_m=12deg", "--set sensor.max_range_m: '12deg' is an angle"}}) {
    const auto r = fc::testing::run_command(FLOORCAST_EXE, base + " --set " + set, room.dir);
    EXPECT_EQ(r.code, 1) << set;
    EXPECT_NE(r.err.find(says), std::string::npos) << r.err;
  }
  // Accepted: the run gets as far as the missing port.
  const auto ok = fc::testing::run_command(
      FLOORCAST_EXE, base + " --set run.jump_m=30cm --set run.relocalize_turn_radps=30deg/s",
      room.dir);
  EXPECT_EQ(ok.code, 1);
  EXPECT_NE(ok.err.find("no such device"), std::string::npos) << ok.err;
}

// A start off the free space is refused before any device is opened (the port named here does
// not exist: the error must be the start's).
TEST(RunCommand, AStartOffTheFreeSpaceIsRefused) {
  Room room;
  const auto d = room.dir.path();
  for (const auto& [start, says] :
       {std::pair{"0:20,1.5,0", "outside module 0's map"}, {"0:2.2,3.0,0", "free space"}}) {
    const auto r = fc::testing::run_command(
        FLOORCAST_EXE,
        "run --floors " + (d / "floors").string() + " --building " +
            (d / "building.yaml").string() +
            " --roomba /dev/floorcast-no-such-port --lidar udp://127.0.0.1:1 --start " + start,
        room.dir);
    EXPECT_EQ(r.code, 1) << start;
    EXPECT_NE(r.err.find(says), std::string::npos) << r.err;
    EXPECT_EQ(r.err.find("no such device"), std::string::npos) << r.err;
  }
}

// An output naming an input of the run (issue 16) is refused before any device is opened, and
// the input is kept.
TEST(RunCommand, AnOutputNamingAnInputIsRefused) {
  Room room;
  const auto d = room.dir.path();
  const std::string building = fc::testing::read_text(d / "building.yaml");
  for (const char* option : {"--record", "--telemetry", "--estimate", "--events"}) {
    const auto r = fc::testing::run_command(
        FLOORCAST_EXE,
        "run --floors " + (d / "floors").string() + " --building " +
            (d / "building.yaml").string() +
            " --roomba /dev/floorcast-no-such-port --lidar udp://127.0.0.1:1 --start 0:2,1.5,0 " +
            option + " " + (d / "." / "building.yaml").string(),
        room.dir);
    EXPECT_EQ(r.code, 1) << option;
    EXPECT_NE(r.err.find(std::string(option) + " "), std::string::npos) << r.err;
    EXPECT_NE(r.err.find("is the input"), std::string::npos) << r.err;
  }
  EXPECT_EQ(fc::testing::read_text(d / "building.yaml"), building);
}

}  // namespace

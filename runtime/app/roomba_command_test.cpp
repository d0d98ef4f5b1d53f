// `floorcast roomba ...` run as a process against the simulated Roomba on a pty.
#include <fcntl.h>
#include <gtest/gtest.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <thread>

#include "floorcast/sim_roomba/pty_server.hpp"

extern char** environ;

namespace floorcast {
namespace {

using namespace std::chrono_literals;
using sim_roomba::OiDevice;

struct Proc {
  pid_t pid = -1;
  std::string out_path, err_path;
};

Proc spawn(const std::vector<std::string>& args, const std::filesystem::path& dir) {
  Proc p{-1, (dir / "stdout").string(), (dir / "stderr").string()};
  posix_spawn_file_actions_t fa;
  posix_spawn_file_actions_init(&fa);
  posix_spawn_file_actions_addopen(&fa, 1, p.out_path.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  posix_spawn_file_actions_addopen(&fa, 2, p.err_path.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  std::vector<char*> argv;
  std::string exe = FLOORCAST_EXE;
  argv.push_back(exe.data());
  std::vector<std::string> copy = args;
  for (auto& a : copy) argv.push_back(a.data());
  argv.push_back(nullptr);
  EXPECT_EQ(posix_spawn(&p.pid, exe.c_str(), &fa, nullptr, argv.data(), environ), 0);
  posix_spawn_file_actions_destroy(&fa);
  return p;
}

int wait_exit(const Proc& p) {
  int status = 0;
  waitpid(p.pid, &status, 0);
  return WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
}

std::string slurp(const std::string& path) {
  std::ifstream in(path);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

template <class P>
bool eventually(P pred) {
  const auto end = std::chrono::steady_clock::now() + 500ms;
  while (!pred() && std::chrono::steady_clock::now() < end) std::this_thread::sleep_for(1ms);
  return pred();
}

struct RoombaCommand : ::testing::Test {
  io::SteadyClock clock;
  std::filesystem::path dir = std::filesystem::temp_directory_path() /
                              ("fc_roomba_cli_" + std::to_string(::getpid()) + "_" +
                               ::testing::UnitTest::GetInstance()->current_test_info()->name());
  std::unique_ptr<sim_roomba::PtyServer> sim;
  std::string link;
  void SetUp() override {
    std::filesystem::create_directories(dir);
    link = (dir / "roomba").string();
    sim = std::make_unique<sim_roomba::PtyServer>(clock, link);
  }
  void TearDown() override {
    sim.reset();
    std::filesystem::remove_all(dir);
  }
  std::vector<sim_roomba::RecordedCommand> commands() {
    return sim->with_device([](OiDevice& d) { return d.commands(); });
  }
};

TEST_F(RoombaCommand, StatusPrintsModeBatteryHazardsAndEncoders) {
  sim->with_device([](OiDevice& d) {
    d.set_bumps(false, true);
    d.set_battery(15500, 1500, 3000);
  });
  const Proc p = spawn({"roomba", "--port", link, "status"}, dir);
  ASSERT_EQ(wait_exit(p), 0) << slurp(p.err_path);
  const std::string out = slurp(p.out_path);
  EXPECT_NE(out.find("mode: safe"), std::string::npos) << out;
  EXPECT_NE(out.find("battery: 50 % (1500 / 3000 mAh), 15.50 V"), std::string::npos) << out;
  EXPECT_NE(out.find("bumps: left no, right yes"), std::string::npos) << out;
  EXPECT_NE(out.find("cliffs: left no, front left no, front right no, right no"),
            std::string::npos);
  EXPECT_NE(out.find("encoders: left 0, right 0"), std::string::npos) << out;
  // It left the OI in Passive (the simulator reads the last bytes within a few ms of the exit).
  EXPECT_TRUE(eventually([&] {
    return sim->with_device([](OiDevice& d) { return d.mode(); }) == roomba::Mode::passive;
  }));
}

TEST_F(RoombaCommand, DriveStraightForAWhileThenStops) {
  const Proc p = spawn({"roomba", "--port", link, "drive", "--velocity", "0.2", "--radius",
                        "straight", "--for", "600ms"},
                       dir);
  ASSERT_EQ(wait_exit(p), 0) << slurp(p.err_path);
  int peak = 0;
  for (const auto& r : commands())
    if (r.command.opcode == roomba::opcode::kDriveDirect)
      peak = std::max(peak, r.command.left_mmps());
  EXPECT_EQ(peak, 200);
  // The wheels stopped: the simulator reads the last bytes within a few ms of the exit.
  EXPECT_TRUE(eventually(
      [&] { return sim->with_device([](OiDevice& d) { return d.right_mps(); }) == 0.0; }));
  const double x = sim->with_device([](OiDevice& d) { return d.true_pose().x; });
  EXPECT_NEAR(x, 0.2 * 0.6, 0.04);  // less the 0.2 s ramp at 1 m/s^2, plus the ramp down
  EXPECT_NE(slurp(p.out_path).find("odometry: x 0.1"), std::string::npos) << slurp(p.out_path);
}

// 600 ms, not just the 0.1 s ramp: under a parallel ctest the driver's thread may run late, and
// the peak must still be reached before the command ends.
TEST_F(RoombaCommand, DriveTurnInPlace) {
  const Proc p = spawn(
      {"roomba", "--port", link, "drive", "--velocity", "0.1", "--radius", "ccw", "--for", "600ms"},
      dir);
  ASSERT_EQ(wait_exit(p), 0) << slurp(p.err_path);
  int right = 0, left = 0;
  for (const auto& r : commands())
    if (r.command.opcode == roomba::opcode::kDriveDirect && r.command.right_mmps() > right) {
      right = r.command.right_mmps();
      left = r.command.left_mmps();
    }
  EXPECT_EQ(right, 100);
  EXPECT_EQ(left, -100);
}

TEST_F(RoombaCommand, BeepSendsASongAndPlaysIt) {
  const Proc p = spawn({"roomba", "--port", link, "beep"}, dir);
  ASSERT_EQ(wait_exit(p), 0) << slurp(p.err_path);
  bool song = false, play = false;
  for (const auto& r : commands()) {
    song |= r.command.opcode == roomba::opcode::kSong;
    play |= r.command.opcode == roomba::opcode::kPlay;
  }
  EXPECT_TRUE(song && play);
}

TEST_F(RoombaCommand, SigtermStopsTheMotorsWithin100ms) {
  const Proc p =
      spawn({"roomba", "--port", link, "drive", "--velocity", "0.3", "--for", "20s"}, dir);
  const auto moving_by = std::chrono::steady_clock::now() + 5s;
  while (sim->with_device([](OiDevice& d) { return d.right_mps(); }) < 0.1 &&
         std::chrono::steady_clock::now() < moving_by)
    std::this_thread::sleep_for(2ms);
  ASSERT_GE(sim->with_device([](OiDevice& d) { return d.right_mps(); }), 0.1) << slurp(p.err_path);
  const core::TimePoint t = clock.now();
  ASSERT_EQ(::kill(p.pid, SIGTERM), 0);
  const int code = wait_exit(p);
  EXPECT_EQ(code, 1);
  EXPECT_NE(slurp(p.err_path).find("stopped by a signal"), std::string::npos) << slurp(p.err_path);
  std::this_thread::sleep_for(50ms);
  const auto stop = sim->with_device([&](OiDevice& d) { return d.first_stop_at_or_after(t); });
  ASSERT_TRUE(stop);
  EXPECT_LE(*stop - t, 100ms);
  EXPECT_TRUE(eventually(
      [&] { return sim->with_device([](OiDevice& d) { return d.right_mps(); }) == 0.0; }));
}

TEST_F(RoombaCommand, MissingPortIsOneLineAndExitOne) {
  const Proc p =
      spawn({"roomba", "--port", (dir / "nothing").string(), "--timeout", "300ms", "status"}, dir);
  EXPECT_EQ(wait_exit(p), 1);
  const std::string err = slurp(p.err_path);
  EXPECT_EQ(err.rfind("floorcast: roomba: no Open Interface", 0), 0u) << err;
  EXPECT_NE(err.find("nothing"), std::string::npos) << err;
  EXPECT_EQ(std::count(err.begin(), err.end(), '\n'), 1) << err;
}

}  // namespace
}  // namespace floorcast

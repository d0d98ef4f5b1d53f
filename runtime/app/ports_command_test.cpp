// `floorcast ports` run as a process against the Roomba and RPLIDAR simulators on ptys: each is
// identified by what it answers, and a port that cannot be opened is reported, not fatal.
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <cstdlib>
#include <fstream>
#include <numbers>
#include <sstream>

#include "floorcast/io/clock.hpp"
#include "floorcast/io/serial_port.hpp"
#include "floorcast/sim_roomba/pty_server.hpp"
#include "floorcast/sim_rplidar/pty_server.hpp"
#include "floorcast/testing/testing.hpp"

namespace floorcast {
namespace {

using CliRun = testing::CommandResult;

CliRun run(const std::string& args, const testing::TempDir& dir) {
  return testing::run_command(FLOORCAST_EXE, args, dir);
}

// The simulated A1 in a 6 m x 4 m room at (2, 1), heading +y, served on a pty by a thread.
struct SimulatedLidar {
  io::SteadyClock clock;
  sim_rplidar::RectangleRoom room{0, 0, 6, 4};
  sim_rplidar::PtyServer server{clock, room, {2.0, 1.0, std::numbers::pi / 2}};
  std::string port() const { return server.port(); }
};

std::string line_of(const std::string& out, const std::string& port) {
  const auto i = out.find(port + ": ");
  if (i == std::string::npos) return {};
  return out.substr(i, out.find('\n', i) - i);
}

TEST(PortsCommand, TellsTheRoombaFromTheRplidar) {
  io::SteadyClock clock;
  sim_roomba::PtyServer roomba(clock);
  SimulatedLidar lidar;
  testing::TempDir dir;
  const std::string missing = (dir / "ttyUSB9").string();
  const auto r = run("ports " + roomba.port() + " " + lidar.port() + " " + missing, dir);
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(line_of(r.out, roomba.port()).find("roomba: Roomba Open Interface, mode passive"),
            std::string::npos)
      << r.out;
  EXPECT_NE(line_of(r.out, lidar.port()).find("rplidar: RPLIDAR model 24"), std::string::npos)
      << r.out;
  EXPECT_NE(line_of(r.out, missing).find("unknown: cannot probe"), std::string::npos) << r.out;
}

TEST(PortsCommand, AScanningRplidarIsRecognisedToo) {
  SimulatedLidar lidar;
  testing::TempDir dir;
  // Leave the simulated A1 scanning, as a crashed program would: it streams unprompted.
  {
    io::SerialPort port(lidar.port(), lidar.clock);
    const std::uint8_t scan[] = {0xA5, 0x20};
    port.write(scan);
    std::uint8_t buf[64];
    ASSERT_GT(port.read(buf, lidar.clock.now() + core::seconds(1.0)), 0u);  // it streams
  }
  const auto r = run("ports " + lidar.port(), dir);
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.out.find("rplidar: RPLIDAR"), std::string::npos) << r.out;
}

// The Roomba's pty given a USB identity in a fake sysfs tree (as Linux lays out an FTDI cable):
// ports names the packaged rule that gives it /dev/roomba and prints the serial-pinned line.
TEST(PortsCommand, RecommendsTheUdevRuleForWhatItFinds) {
  io::SteadyClock clock;
  sim_roomba::PtyServer roomba(clock);
  testing::TempDir dir;
  const auto tty = std::filesystem::canonical(roomba.port()).filename().string();
  const auto usb = dir / "sys/devices/pci0000:00/usb1/1-2";
  std::filesystem::create_directories(usb / "1-2:1.0");
  testing::write_text(usb / "idVendor", "0403\n");
  testing::write_text(usb / "idProduct", "6015\n");
  testing::write_text(usb / "serial", "DN026XYZ\n");
  std::filesystem::create_directories(dir / "sys/class/tty" / tty);
  std::filesystem::create_directory_symlink(usb / "1-2:1.0",
                                            dir / "sys/class/tty" / tty / "device");
  const auto r = run("ports " + roomba.port() + " --sysfs " + (dir / "sys").string(), dir);
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(line_of(r.out, roomba.port()).find("(usb 0403:6015 serial DN026XYZ)"),
            std::string::npos)
      << r.out;
  EXPECT_NE(r.out.find(roomba.port() + ": /dev/roomba by the package's rule for usb 0403:6015 "
                                       "(/lib/udev/rules.d/60-floorcast.rules)"),
            std::string::npos)
      << r.out;
  EXPECT_NE(r.out.find("SUBSYSTEM==\"tty\", ATTRS{idVendor}==\"0403\", ATTRS{idProduct}==\"6015\", "
                       "ATTRS{serial}==\"DN026XYZ\", SYMLINK+=\"roomba\""),
            std::string::npos)
      << r.out;
}

TEST(PortsCommand, RefusesAnAbsurdTimeout) {
  testing::TempDir dir;
  const auto r = run("ports /dev/null --timeout 100", dir);
  EXPECT_EQ(r.code, 1);
  EXPECT_NE(r.err.find("--timeout"), std::string::npos) << r.err;
}

}  // namespace
}  // namespace floorcast

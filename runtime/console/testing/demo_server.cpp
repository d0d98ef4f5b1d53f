// console-demo-server: the console over the fake robot (fake_robot.hpp) on the fixture
// building, for the browser test and for trying the page by hand:
//   console-demo-server --dir /tmp/demo [--address 127.0.0.1:0]
// Prints "url=http://HOST:PORT/" once serving, then one line per request the robot takes;
// runs until SIGINT or SIGTERM.
#include <signal.h>

#include <cstring>
#include <iostream>
#include <string>

#include "fake_robot.hpp"
#include "fixture.hpp"
#include "floorcast/console/server.hpp"

int main(int argc, char** argv) {
  std::string dir, address = "127.0.0.1:0";
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--dir" && i + 1 < argc) {
      dir = argv[++i];
    } else if (a == "--address" && i + 1 < argc) {
      address = argv[++i];
    } else {
      std::cerr << "usage: console-demo-server --dir DIR [--address HOST:PORT]\n";
      return 2;
    }
  }
  if (dir.empty()) {
    std::cerr << "console-demo-server: --dir DIR is required (the fixture's grids go there)\n";
    return 2;
  }
  // Block the signals before any thread starts, so every thread inherits the mask and main
  // alone takes them in sigwait.
  sigset_t set;
  sigemptyset(&set);
  sigaddset(&set, SIGINT);
  sigaddset(&set, SIGTERM);
  pthread_sigmask(SIG_BLOCK, &set, nullptr);
  try {
    using namespace floorcast;
    const console::Site site = console::testing::write_fixture_site(dir);
    robot::StatusBoard board;
    console::testing::FakeRobot robot(board, std::cout);
    const auto server = console::start(board, site, address, false);
    std::cout << "url=" << server->url() << std::endl;
    int sig = 0;
    sigwait(&set, &sig);
    board.close();
  } catch (const std::exception& e) {
    std::cerr << "console-demo-server: " << e.what() << "\n";
    return 1;
  }
  return 0;
}

#pragma once
// A scripted robot behind a StatusBoard, for the console's browser test and for looking at the
// page without a simulator (console-demo-server). Not a simulation: it takes the console's
// requests, drives straight at 0.4 m/s to a goal, and publishes what the real loop publishes
// (a particle cloud, a scan cast on the fixture's grid, the route, progress, battery, cycle
// times) ten times a second. Every request it takes is written as one line to `log`.
#include <atomic>
#include <condition_variable>
#include <mutex>
#include <ostream>
#include <random>
#include <thread>

#include "floorcast/artifacts/occupancy_grid.hpp"
#include "floorcast/robot/status.hpp"

namespace floorcast::console::testing {

class FakeRobot {
 public:
  // Starts localized at `start` in module 0.
  FakeRobot(robot::StatusBoard& board, std::ostream& log, core::Pose2 start = {1.5, 1.5, 0.0});
  ~FakeRobot();
  FakeRobot(const FakeRobot&) = delete;
  FakeRobot& operator=(const FakeRobot&) = delete;

 private:
  void run();
  void step(double dt);
  void handle(const robot::Request& r);
  void publish();

  robot::StatusBoard& board_;
  std::ostream& log_;
  std::mt19937 rng_{12};
  artifacts::OccupancyGrid grids_[2];
  robot::Status s_;
  std::size_t next_vertex_ = 0;  // of s_.path, while driving
  double driven_m_ = 0, route_m_ = 0;
  int announced_ = 0;  // quarters of the route announced
  double localizing_left_s_ = 0;
  std::mutex mutex_;
  std::condition_variable wake_;
  bool stop_ = false;
  std::thread thread_;
};

}  // namespace floorcast::console::testing

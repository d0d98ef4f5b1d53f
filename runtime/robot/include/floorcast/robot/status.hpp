#pragma once
// The robot's state as the operator sees it, and what the operator asks: the seam between the
// run loop (runtime/robot, `floorcast run`) and its front ends (the browser console of
// runtime/console, the terminal). The loop publishes a Status a few times a second and takes
// the operator's Requests once per cycle; neither side ever waits for the other: publish()
// copies under a mutex into storage that is reused (no allocation once the vectors have grown
// to their largest), take_request() does not block.
#include <Eigen/Core>
#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <deque>
#include <mutex>
#include <string>
#include <vector>

#include "floorcast/core/geometry.hpp"
#include "floorcast/core/pose.hpp"
#include "floorcast/io/base.hpp"

namespace floorcast::robot {

enum class RunState {
  idle,        // no pose yet: waiting for a start pose (or a global localization request)
  localizing,  // global localization running; the robot holds still
  ready,       // localized, no goal
  driving,     // following the route
  lift,        // at or in a lift (the message says which LiftState)
  lost,        // the filter's `lost` above the threshold: stopped, relocalizing
  stopped,     // the operator (or a fault) stopped the robot; resume() continues
  arrived,     // at the goal
  fault,       // a device is down (the message says which); the robot is stopped
};
inline const char* to_string(RunState s) {
  switch (s) {
    case RunState::idle:
      return "idle";
    case RunState::localizing:
      return "localizing";
    case RunState::ready:
      return "ready";
    case RunState::driving:
      return "driving";
    case RunState::lift:
      return "lift";
    case RunState::lost:
      return "lost";
    case RunState::stopped:
      return "stopped";
    case RunState::arrived:
      return "arrived";
    case RunState::fault:
      return "fault";
  }
  return "?";
}

// Milliseconds of machine (steady) time per stage of one cycle: the appendix's Figures 27-31.
struct CycleTimes {
  double sensors_ms = 0;       // Roomba poll and odometry
  double lidar_ms = 0;         // waiting for / taking the latest scan
  double localization_ms = 0;  // the MCL update (0 on a cycle without a scan)
  double navigation_ms = 0;    // route, follower, avoidance
  double total_ms = 0;         // the whole cycle, device waits included
};

struct Status {
  std::uint64_t sequence = 0;  // set by StatusBoard::publish, increasing
  double t_s = 0;              // the robot's clock (seconds)
  RunState state = RunState::idle;
  std::string message;  // the newest announcement, as spoken ("25 percent", "lost", ...)
  int module = -1;      // the module whose map frame every position below is in
  int floor = 0;
  bool localized = false;
  core::Pose2 pose;                                      // the estimate (m, m, rad)
  Eigen::Matrix3d covariance = Eigen::Matrix3d::Zero();  // m^2, m^2, rad^2 on the diagonal
  double lost = 0;                                       // the filter's health, 0..1
  std::vector<core::Pose2> particles;                    // a subsample (at most ~1000)
  std::vector<core::Vec2> scan;                          // beam end points, map frame
  std::vector<core::Vec2> path;                          // the current leg, module frame
  bool has_goal = false;
  int goal_module = -1;
  core::Vec2 goal;      // goal_module's frame
  double progress = 0;  // share of the route driven, 0..1
  io::Battery battery;
  CycleTimes cycle;  // the newest cycle's
};

// What the operator asks (console clicks and buttons). Poses and points are in the frame of
// `module`.
struct Request {
  enum class Kind {
    set_start,  // pose known: start tracking at `pose` in `module`
    global,     // pose unknown: global localization in `module`
    set_goal,   // drive to pose.x, pose.y in `module` (pose.theta ignored)
    stop,       // stop the wheels now and hold
    resume,     // continue what was stopped
  };
  Kind kind = Kind::stop;
  int module = -1;
  core::Pose2 pose;
};

class StatusBoard {
 public:
  // The loop's side. Copies `s` (sequence set here) and wakes every waiter.
  void publish(const Status& s) {
    {
      std::lock_guard lock(mutex_);
      const std::uint64_t next = latest_.sequence + 1;
      latest_ = s;  // vector and string assignment reuse the capacity they already have
      latest_.sequence = next;
    }
    changed_.notify_all();
  }
  // One pending request, oldest first; false when there is none. Never blocks.
  bool take_request(Request& out) {
    std::lock_guard lock(mutex_);
    if (requests_.empty()) return false;
    out = requests_.front();
    requests_.pop_front();
    return true;
  }

  // The front ends' side.
  Status latest() const {
    std::lock_guard lock(mutex_);
    return latest_;
  }
  // Waits until a status newer than `after` is published (then copies it into `out` and
  // returns true), the board is closed, or `timeout` passes.
  bool wait_newer(std::uint64_t after, std::chrono::milliseconds timeout, Status& out) const {
    std::unique_lock lock(mutex_);
    changed_.wait_for(lock, timeout, [&] { return closed_ || latest_.sequence > after; });
    if (latest_.sequence <= after) return false;
    out = latest_;
    return true;
  }
  void request(const Request& r) {
    std::lock_guard lock(mutex_);
    if (requests_.size() < kMaxPending) requests_.push_back(r);  // a flood is dropped, not queued
  }
  // The run is over: waiters return at once.
  void close() {
    {
      std::lock_guard lock(mutex_);
      closed_ = true;
    }
    changed_.notify_all();
  }
  bool closed() const {
    std::lock_guard lock(mutex_);
    return closed_;
  }

 private:
  static constexpr std::size_t kMaxPending = 64;
  mutable std::mutex mutex_;
  mutable std::condition_variable changed_;
  Status latest_;
  std::deque<Request> requests_;
  bool closed_ = false;
};

}  // namespace floorcast::robot

#pragma once
// Following a route: regulated pure pursuit (Macenski et al. 2023, "Regulated Pure Pursuit for
// Robot Path Tracking", the nav2 controller) with the reactive avoidance of VFH+ (Ulrich &
// Borenstein 1998) on the latest scan, bump recovery, blockage detection and progress events.
// Pure computation: step(pose, scan, hazards, time) -> command + events, no I/O, so the main
// loop, the simulator and the tests call the same code. docs/navigation.md#following.
#include <array>
#include <optional>
#include <string>
#include <vector>

#include "floorcast/core/pose.hpp"
#include "floorcast/core/time.hpp"
#include "floorcast/io/base.hpp"
#include "floorcast/io/scan.hpp"
#include "floorcast/nav/route.hpp"

namespace floorcast::nav {

struct FollowerConfig {
  // Limits of the base (Roomba 500/600: 0.5 m/s; kept below for a LIDAR at 5.5 Hz).
  double max_v_mps = 0.35;
  double max_omega_radps = 1.5;
  double max_accel_mps2 = 0.5;    // |dv/dt|; an obstacle stop is exempt (brakes at once)
  double max_alpha_radps2 = 3.0;  // |domega/dt|
  // Pure pursuit: look-ahead = clamp(|v| * lookahead_time_s, min, max).
  double lookahead_time_s = 1.5;
  double min_lookahead_m = 0.3;
  double max_lookahead_m = 0.9;
  double rotate_in_place_rad = 0.9;  // |heading error| above this: turn on the spot
  double regulated_radius_m = 0.9;   // slow down on curves tighter than this radius
  double obstacle_slowdown_m = 0.6;  // slow down when the nearest return ahead is closer
  double approach_distance_m = 0.5;  // slow down within this distance of the goal
  double min_speed_mps = 0.05;       // regulation never drops the speed below this
  double goal_tolerance_m = 0.10;
  // A goal with a heading: at the position, turn on the spot until within this of it.
  double goal_heading_tolerance_rad = 0.1;
  // Safety.
  double robot_radius_m = 0.17;
  double stop_margin_m = 0.05;  // stop when a return is within radius + margin ahead
  // VFH+ (Ulrich & Borenstein 1998): polar histogram of the returns within the window.
  int vfh_sectors = 72;  // 5 degree sectors
  double vfh_window_m = 1.2;
  // Enlargement radius = robot radius + this; below the mesh's clearance (0.03 m on the
  // campus), or a path along the eroded boundary is blocked by the walls it keeps clear of.
  double vfh_safety_m = 0.02;
  double vfh_threshold_high = 0.35;  // hysteresis thresholds on the (normalised) density
  double vfh_threshold_low = 0.20;
  double vfh_mu_target = 5.0, vfh_mu_heading = 2.0, vfh_mu_previous = 2.0;  // cost weights
  // Bump recovery and blockage.
  double backoff_speed_mps = 0.1;
  double backoff_time_s = 1.0;
  double bump_turn_time_s = 1.0;
  double blocked_time_s = 3.0;  // stopped by obstacles this long: report Blocked
  // No progress along the path (the projection advanced less than progress_step_m) for this
  // long: report Blocked too, again after each further period. A robot steered away by VFH+
  // and back by the pursuit oscillates or creeps without ever standing still.
  double no_progress_time_s = 6.0;
  double progress_step_m = 0.1;
  core::Pose2 lidar_mount;  // the LIDAR frame in the robot frame
  void validate() const;
};

enum class EventKind { Progress, Portal, Lift, GoalReached, ObstacleStop, Bump, Blocked };
const char* to_string(EventKind k);

struct Event {
  EventKind kind = EventKind::Progress;
  int percent = 0;        // Progress: 25, 50, 75, 100
  std::string portal_id;  // Portal, Lift
  LiftState lift = LiftState::WaitAtDoor;
  int module = -1;   // the module the robot is in (after a portal: the new one)
  core::Vec2 where;  // Blocked: the nearest return, map frame
};

struct FollowerOutput {
  io::DriveCommand command;
  std::vector<Event> events;
};

// One leg's controller: pure pursuit toward the carrot, steered through the VFH+ valleys.
class PathFollower {
 public:
  // goal_heading_rad: the heading to turn to at the end (map frame), none = position only.
  PathFollower(const FollowerConfig& config, std::vector<core::Vec2> path,
               std::optional<double> goal_heading_rad = std::nullopt);
  // The command for this instant; appends ObstacleStop / Bump / Blocked events.
  io::DriveCommand step(const core::Pose2& pose, const io::Scan& scan, const io::Hazards& hazards,
                        core::TimePoint now, std::vector<Event>& events);
  bool reached() const { return reached_; }
  double travelled_m() const { return s_; }  // arc length of the pose's projection
  double length_m() const { return cum_.back(); }
  const std::vector<core::Vec2>& path() const { return path_; }
  // The rest of the path: from the pose's projection onto it to its end.
  std::vector<core::Vec2> path_ahead() const;

 private:
  core::Vec2 at_arc(double s) const;
  void project(core::Vec2 p);
  // VFH+ direction (robot frame, radians) nearest the target, false when every sector is
  // blocked; also the gap to the nearest return in the swept path ahead and that return, and
  // the first return on the straight run to the carrot (2 radii toward it when there is none).
  bool vfh_direction(const io::Scan& scan, double target, double carrot_distance, double& out,
                     double& nearest_ahead, core::Vec2& nearest_point, core::Vec2& in_the_way);

  FollowerConfig c_;
  std::vector<core::Vec2> path_;
  std::vector<double> cum_;
  std::size_t seg_ = 0;
  double s_ = 0.0;
  bool reached_ = false;
  std::optional<double> goal_heading_;
  bool at_goal_position_ = false;  // turning to goal_heading_
  io::DriveCommand last_;
  core::TimePoint last_time_{};
  bool have_time_ = false;
  std::vector<std::uint8_t> blocked_sectors_;  // VFH+ binary histogram (hysteresis)
  std::vector<double> density_;
  double previous_direction_ = 0.0;
  // Bump recovery: back off until backoff_end_, then turn until turn_end_.
  bool bumped_before_ = false;
  core::TimePoint backoff_end_{}, turn_end_{};
  double turn_sign_ = 1.0;
  bool recovering_ = false;
  // Blockage.
  bool stopped_ = false, blocked_reported_ = false;
  core::TimePoint stopped_since_{};
  bool stop_reported_ = false;
  double progress_mark_m_ = 0.0;  // the projection when progress_since_ was last reset
  core::TimePoint progress_since_{};
};

// A whole route: one PathFollower per leg, progress over the route's length, portal and lift
// events. At a lift door it stops and reports WaitAtDoor; the main loop calls lift_arrived()
// once the robot is in the car at the new floor, which starts the next leg (Enter, Ride and
// Leave are the main loop's to announce; the follower emits no event for them).
class RouteFollower {
 public:
  RouteFollower(const FollowerConfig& config, Route route);
  FollowerOutput step(const core::Pose2& pose, const io::Scan& scan, const io::Hazards& hazards,
                      core::TimePoint now);
  // The same into `out`, whose event storage is reused (the run loop's cycle allocates
  // nothing once it has grown).
  void step(const core::Pose2& pose, const io::Scan& scan, const io::Hazards& hazards,
            core::TimePoint now, FollowerOutput& out);
  void lift_arrived();
  // Replaces the rest of the current leg by `path` (from where the robot stands to the leg's
  // end; a detour round what blocks it, nav::plan_detour): the route's length and progress
  // keep what was driven.
  void replace_leg_path(std::vector<core::Vec2> path);
  // The rest of the current leg from the robot's projection onto it.
  std::vector<core::Vec2> leg_path_ahead() const { return follower_.path_ahead(); }
  bool done() const { return done_; }
  bool waiting_for_lift() const { return waiting_lift_; }
  std::size_t leg() const { return leg_; }
  int module() const { return route_.legs[leg_].module; }
  double progress() const;  // travelled share of the route length, 0..1
  const Route& route() const { return route_; }

 private:
  void emit_progress(std::vector<Event>& events);
  std::optional<double> leg_goal_heading(std::size_t leg) const;  // the route's, last leg only
  FollowerConfig c_;
  Route route_;
  std::size_t leg_ = 0;
  PathFollower follower_;
  double done_before_m_ = 0.0;  // lengths of the finished legs
  int next_percent_ = 25;
  bool waiting_lift_ = false, done_ = false;
};

}  // namespace floorcast::nav

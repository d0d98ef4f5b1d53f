#include "floorcast/nav/follower.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "floorcast/core/error.hpp"

namespace floorcast::nav {

namespace {
constexpr double kPi = std::numbers::pi;
}

const char* to_string(EventKind k) {
  switch (k) {
    case EventKind::Progress:
      return "progress";
    case EventKind::Portal:
      return "portal";
    case EventKind::Lift:
      return "lift";
    case EventKind::GoalReached:
      return "goal_reached";
    case EventKind::ObstacleStop:
      return "obstacle_stop";
    case EventKind::Bump:
      return "bump";
    case EventKind::Blocked:
      return "blocked";
  }
  return "?";
}

void FollowerConfig::validate() const {
  auto positive = [](double v, const char* name) {
    if (!(std::isfinite(v) && v > 0))
      core::fail("follower option ", name, " = ", v, ": expected > 0");
  };
  positive(max_v_mps, "max_v_mps");
  positive(max_omega_radps, "max_omega_radps");
  positive(max_accel_mps2, "max_accel_mps2");
  positive(max_alpha_radps2, "max_alpha_radps2");
  positive(lookahead_time_s, "lookahead_time_s");
  positive(min_lookahead_m, "min_lookahead_m");
  if (!(max_lookahead_m >= min_lookahead_m))
    core::fail("follower option max_lookahead_m = ", max_lookahead_m,
               ": expected >= min_lookahead_m");
  positive(rotate_in_place_rad, "rotate_in_place_rad");
  positive(regulated_radius_m, "regulated_radius_m");
  positive(obstacle_slowdown_m, "obstacle_slowdown_m");
  positive(approach_distance_m, "approach_distance_m");
  positive(min_speed_mps, "min_speed_mps");
  positive(goal_tolerance_m, "goal_tolerance_m");
  positive(goal_heading_tolerance_rad, "goal_heading_tolerance_rad");
  positive(robot_radius_m, "robot_radius_m");
  positive(vfh_window_m, "vfh_window_m");
  positive(backoff_speed_mps, "backoff_speed_mps");
  positive(blocked_time_s, "blocked_time_s");
  positive(no_progress_time_s, "no_progress_time_s");
  positive(progress_step_m, "progress_step_m");
  if (vfh_sectors < 8 || vfh_sectors > 720)
    core::fail("follower option vfh_sectors = ", vfh_sectors, ": expected 8 .. 720");
  if (!(vfh_threshold_low >= 0 && vfh_threshold_low <= vfh_threshold_high))
    core::fail("follower option vfh_threshold_low = ", vfh_threshold_low,
               ": expected 0 <= low <= vfh_threshold_high");
}

PathFollower::PathFollower(const FollowerConfig& config, std::vector<core::Vec2> path,
                           std::optional<double> goal_heading_rad)
    : c_(config), path_(std::move(path)), goal_heading_(goal_heading_rad) {
  c_.validate();
  if (goal_heading_ && !std::isfinite(*goal_heading_))
    core::fail("follower: goal heading ", *goal_heading_, ": expected a finite angle");
  if (path_.empty()) core::fail("follower: an empty path");
  if (path_.size() == 1) path_.push_back(path_.front());
  cum_.assign(path_.size(), 0.0);
  for (std::size_t i = 1; i < path_.size(); ++i)
    cum_[i] = cum_[i - 1] + norm(path_[i] - path_[i - 1]);
  blocked_sectors_.assign(std::size_t(c_.vfh_sectors), 0);
  density_.assign(std::size_t(c_.vfh_sectors), 0.0);
}

std::vector<core::Vec2> PathFollower::path_ahead() const {
  std::vector<core::Vec2> out{at_arc(s_)};
  for (std::size_t i = 0; i < path_.size(); ++i)
    if (cum_[i] > s_) out.push_back(path_[i]);
  if (out.size() == 1) out.push_back(path_.back());
  return out;
}

core::Vec2 PathFollower::at_arc(double s) const {
  if (s >= cum_.back()) return path_.back();
  const auto it = std::upper_bound(cum_.begin(), cum_.end(), s);
  const std::size_t i = std::size_t(it - cum_.begin());  // cum_[i-1] <= s < cum_[i]
  const double len = cum_[i] - cum_[i - 1];
  const double t = len > 0 ? (s - cum_[i - 1]) / len : 0.0;
  return path_[i - 1] + t * (path_[i] - path_[i - 1]);
}

void PathFollower::project(core::Vec2 p) {
  // The nearest point among the segments from the current one on, within a short window: the
  // projection only moves forward, so a path that doubles back is not short-cut.
  double best = 1e300, best_s = s_;
  std::size_t best_seg = seg_;
  for (std::size_t i = seg_; i + 1 < path_.size() && cum_[i] <= s_ + 2.0 * c_.max_lookahead_m;
       ++i) {
    const core::Vec2 q = closest_on_segment(p, path_[i], path_[i + 1]);
    const double d = norm(q - p);
    if (d < best - 1e-12) {
      best = d;
      best_seg = i;
      best_s = cum_[i] + norm(q - path_[i]);
    }
  }
  if (best_s >= s_) {
    s_ = best_s;
    seg_ = best_seg;
  }
}

bool PathFollower::vfh_direction(const io::Scan& scan, double target, double carrot_distance,
                                 double& out, double& nearest_ahead, core::Vec2& nearest_point,
                                 core::Vec2& in_the_way) {
  // VFH+ (Ulrich & Borenstein 1998, sections 2.1-2.4) on a robot-centred window: every return
  // within the window adds m = (1 - r / window)^2 to the sectors it blocks after enlargement
  // by the robot radius + safety (gamma = asin(R / r)); a binary histogram with hysteresis
  // then marks sectors blocked; the candidate directions are the free sectors, and the chosen
  // one minimises mu1 |c - target| + mu2 |c - heading| + mu3 |c - previous|.
  const int n = c_.vfh_sectors;
  const double width = 2.0 * kPi / n;
  std::fill(density_.begin(), density_.end(), 0.0);
  const double enlarge = c_.robot_radius_m + c_.vfh_safety_m;
  nearest_ahead = 1e300;
  // The straight run to the carrot (not beyond: a goal near a wall has the wall behind it),
  // swept by the base: when no return lies in it the path
  // is followed as planned (it keeps the mesh's clearance), and VFH+ only steers when
  // something unmapped stands in the way. Without this the histogram closes narrow doorways
  // whose jambs the path clears by a few centimetres.
  const core::Vec2 goal_dir{std::cos(target), std::sin(target)};
  bool corridor_clear = true;
  double first_along = 1e300;
  in_the_way = {2.0 * c_.robot_radius_m * goal_dir.x, 2.0 * c_.robot_radius_m * goal_dir.y};
  for (std::size_t i = 0; i < scan.size(); ++i) {
    const double r = scan.range_m[i];
    if (!(r > 0.0) || !std::isfinite(r)) continue;
    const core::Vec2 p = c_.lidar_mount.transform(
        {r * std::cos(double(scan.bearing_rad[i])), r * std::sin(double(scan.bearing_rad[i]))});
    const double along = dot(p, goal_dir);
    if (along > 0 && along < carrot_distance &&
        std::abs(cross(goal_dir, p)) < c_.robot_radius_m + c_.stop_margin_m) {
      corridor_clear = false;
      if (along < first_along) {
        first_along = along;
        in_the_way = p;
      }
    }
  }
  for (std::size_t i = 0; i < scan.size(); ++i) {
    const double r = scan.range_m[i];
    if (!(r > 0.0) || !std::isfinite(r)) continue;
    const core::Vec2 p = c_.lidar_mount.transform(
        {r * std::cos(double(scan.bearing_rad[i])), r * std::sin(double(scan.bearing_rad[i]))});
    const double d = norm(p), beta = std::atan2(p.y, p.x);
    // The gap between the base's front edge and a return in its forward swept path.
    if (p.x > 0 && std::abs(p.y) < c_.robot_radius_m) {
      const double gap = p.x - std::sqrt(c_.robot_radius_m * c_.robot_radius_m - p.y * p.y);
      if (gap < nearest_ahead) {
        nearest_ahead = gap;
        nearest_point = p;
      }
    }
    if (d >= c_.vfh_window_m) continue;
    const double m = (1.0 - d / c_.vfh_window_m) * (1.0 - d / c_.vfh_window_m);
    const double gamma = d <= enlarge ? kPi / 2 : std::asin(enlarge / d);
    const int k0 = int(std::floor((beta - gamma) / width)),
              k1 = int(std::floor((beta + gamma) / width));
    for (int k = k0; k <= k1; ++k) density_[std::size_t(((k % n) + n) % n)] += m;
  }
  bool any_free = false;
  for (int k = 0; k < n; ++k) {
    const double h = density_[std::size_t(k)];
    auto& b = blocked_sectors_[std::size_t(k)];
    if (h > c_.vfh_threshold_high)
      b = 1;
    else if (h < c_.vfh_threshold_low)
      b = 0;
    any_free = any_free || !b;
  }
  // A clear swept run to the carrot is followed even when the histogram is closed all round:
  // between a box and a door jamb every sector can exceed the threshold, and standing still
  // there waits for ever.
  if (!any_free && !corridor_clear) return false;
  auto sector_of = [&](double a) {
    return ((int(std::floor(core::wrap_angle(a) / width)) % n) + n) % n;
  };
  auto centre = [&](int k) { return core::wrap_angle((k + 0.5) * width); };
  if (corridor_clear || !blocked_sectors_[std::size_t(sector_of(target))]) {
    out = target;
  } else {
    double best = 1e300;
    for (int k = 0; k < n; ++k) {
      if (blocked_sectors_[std::size_t(k)]) continue;
      const double a = centre(k);
      const double cost = c_.vfh_mu_target * std::abs(core::angle_diff(a, target)) +
                          c_.vfh_mu_heading * std::abs(a) +
                          c_.vfh_mu_previous * std::abs(core::angle_diff(a, previous_direction_));
      if (cost < best) {
        best = cost;
        out = a;
      }
    }
  }
  previous_direction_ = out;
  return true;
}

io::DriveCommand PathFollower::step(const core::Pose2& pose, const io::Scan& scan,
                                    const io::Hazards& hazards, core::TimePoint now,
                                    std::vector<Event>& events) {
  const double dt = have_time_ ? std::clamp(core::to_seconds(now - last_time_), 0.0, 0.5) : 0.1;
  if (!have_time_) progress_since_ = now;
  last_time_ = now;
  have_time_ = true;
  auto limited = [&](io::DriveCommand want, bool brake) {
    io::DriveCommand out = want;
    out.v_mps = std::clamp(out.v_mps, -c_.max_v_mps, c_.max_v_mps);
    out.omega_radps = std::clamp(out.omega_radps, -c_.max_omega_radps, c_.max_omega_radps);
    if (!brake) {
      out.v_mps = std::clamp(out.v_mps, last_.v_mps - c_.max_accel_mps2 * dt,
                             last_.v_mps + c_.max_accel_mps2 * dt);
    }
    out.omega_radps = std::clamp(out.omega_radps, last_.omega_radps - c_.max_alpha_radps2 * dt,
                                 last_.omega_radps + c_.max_alpha_radps2 * dt);
    last_ = out;
    return out;
  };
  if (reached_) return limited(io::DriveCommand::stop(), true);

  // Bump: back off, then turn away from the bumped side.
  const bool bumped = hazards.bumped();
  if (bumped && !bumped_before_) {
    recovering_ = true;
    backoff_end_ = now + core::seconds(c_.backoff_time_s);
    turn_end_ = backoff_end_ + core::seconds(c_.bump_turn_time_s);
    turn_sign_ = hazards.bump_left && !hazards.bump_right ? -1.0 : 1.0;
    if (hazards.bump_left && hazards.bump_right) turn_sign_ = -1.0;
    Event e;
    e.kind = EventKind::Bump;
    e.where = pose.position();
    events.push_back(e);
  }
  bumped_before_ = bumped;
  if (recovering_) {
    if (now < backoff_end_) return limited({-c_.backoff_speed_mps, 0.0}, true);
    if (now < turn_end_) return limited({0.0, turn_sign_ * 0.5 * c_.max_omega_radps}, false);
    recovering_ = false;
  }

  project(pose.position());
  const double remaining = norm(path_.back() - pose.position());
  if (at_goal_position_ || remaining <= c_.goal_tolerance_m ||
      (s_ >= cum_.back() - 1e-9 && remaining <= 2.0 * c_.goal_tolerance_m)) {
    // At the position; with a goal heading, a final turn on the spot to it (the position is
    // not re-checked: turning in place does not move a differential drive's centre).
    at_goal_position_ = true;
    const double error = goal_heading_ ? core::angle_diff(*goal_heading_, pose.theta) : 0.0;
    if (std::abs(error) <= c_.goal_heading_tolerance_rad) {
      reached_ = true;
      return limited(io::DriveCommand::stop(), true);
    }
    // Proportional, with a floor so that the last few degrees are not crawled.
    const double w =
        std::copysign(std::clamp(2.0 * std::abs(error), 0.3, 0.8 * c_.max_omega_radps), error);
    return limited({0.0, w}, true);
  }

  // Pure pursuit: the carrot at the look-ahead arc length beyond the projection.
  const double L = std::clamp(std::abs(last_.v_mps) * c_.lookahead_time_s, c_.min_lookahead_m,
                              c_.max_lookahead_m);
  const core::Vec2 carrot_map = at_arc(s_ + L);
  const core::Vec2 carrot = pose.inverse().transform(carrot_map);
  const double target = std::atan2(carrot.y, carrot.x);

  double direction = target, nearest = 1e300;
  core::Vec2 nearest_point;
  core::Vec2 in_the_way;
  const bool free =
      vfh_direction(scan, target, norm(carrot), direction, nearest, nearest_point, in_the_way);
  const bool must_stop = !free || nearest <= c_.stop_margin_m;
  // Blockage as lack of progress: the projection onto the path has not moved progress_step_m
  // on for no_progress_time_s, whatever the base did meanwhile. Reported at the first return
  // on the run to the carrot (what stands in the way), else ahead of the base.
  if (s_ >= progress_mark_m_ + c_.progress_step_m) {
    progress_mark_m_ = s_;
    progress_since_ = now;
  } else if (core::to_seconds(now - progress_since_) >= c_.no_progress_time_s) {
    Event e;
    e.kind = EventKind::Blocked;
    e.where = pose.transform(in_the_way);
    events.push_back(e);
    progress_since_ = now;
    blocked_reported_ = true;  // one report per stop, whichever timer fired
  }
  if (must_stop) {
    if (!stopped_) {
      stopped_ = true;
      stopped_since_ = now;
      blocked_reported_ = false;
      stop_reported_ = false;
    }
    // Each event once per stop, at what stops the base (map frame): the return within the
    // margin ahead, else (a closed histogram) the first return on the run to the carrot.
    const core::Vec2 where =
        pose.transform(nearest <= c_.stop_margin_m ? nearest_point : in_the_way);
    auto report_once = [&](EventKind kind, bool& reported) {
      if (reported) return;
      Event e;
      e.kind = kind;
      e.where = where;
      events.push_back(e);
      reported = true;
    };
    report_once(EventKind::ObstacleStop, stop_reported_);
    if (core::to_seconds(now - stopped_since_) >= c_.blocked_time_s && !blocked_reported_) {
      report_once(EventKind::Blocked, blocked_reported_);
      progress_since_ = now;  // the no-progress timer starts again from this report
    }
    // Turn toward the free direction on the spot (a round base can), else stand still.
    const double turn =
        free ? std::clamp(2.0 * direction, -c_.max_omega_radps, c_.max_omega_radps) : 0.0;
    return limited({0.0, turn}, true);
  }
  stopped_ = false;

  const double alpha = direction;
  const double to_go = cum_.back() - s_;
  // Near the goal the carrot is the goal itself, closer than the look-ahead: turn toward it
  // on the spot at a smaller error, or the arcs would orbit it.
  const double rotate_above =
      to_go < c_.approach_distance_m ? 0.5 * c_.rotate_in_place_rad : c_.rotate_in_place_rad;
  if (std::abs(alpha) > rotate_above)
    return limited({0.0, std::copysign(c_.max_omega_radps * 0.8, alpha)}, false);
  // Curvature of the arc through the (possibly VFH-steered) carrot at its actual distance:
  // kappa = 2 sin(alpha) / d (Coulter 1992).
  const double d = std::max(norm(carrot), 0.05);
  const double kappa = 2.0 * std::sin(alpha) / d;
  double v = c_.max_v_mps;
  // Regulation (Macenski et al. 2023, section III): slower on tight curves, near obstacles,
  // and when approaching the goal.
  if (std::abs(kappa) > 1e-9 && 1.0 / std::abs(kappa) < c_.regulated_radius_m)
    v *= (1.0 / std::abs(kappa)) / c_.regulated_radius_m;
  if (nearest < c_.obstacle_slowdown_m) v *= nearest / c_.obstacle_slowdown_m;
  if (to_go < c_.approach_distance_m) v *= to_go / c_.approach_distance_m;
  v = std::max(v, c_.min_speed_mps);
  double omega = v * kappa;
  if (std::abs(omega) > c_.max_omega_radps) {  // keep the arc: slow down rather than cut it
    v *= c_.max_omega_radps / std::abs(omega);
    omega = std::copysign(c_.max_omega_radps, omega);
  }
  return limited({v, omega}, false);
}

RouteFollower::RouteFollower(const FollowerConfig& config, Route route)
    : c_(config),
      route_(std::move(route)),
      follower_(config, route_.legs.at(0).points, leg_goal_heading(0)) {
  if (route_.legs.size() != route_.handovers.size() + 1)
    core::fail("route follower: ", route_.legs.size(), " legs but ", route_.handovers.size(),
               " hand-overs");
}

std::optional<double> RouteFollower::leg_goal_heading(std::size_t leg) const {
  return leg + 1 == route_.legs.size() ? route_.goal_heading_rad : std::nullopt;
}

double RouteFollower::progress() const {
  if (route_.length_m <= 0) return done_ ? 1.0 : 0.0;
  return std::clamp((done_before_m_ + follower_.travelled_m()) / route_.length_m, 0.0, 1.0);
}

void RouteFollower::emit_progress(std::vector<Event>& events) {
  while (next_percent_ <= 100 &&
         (progress() * 100.0 >= next_percent_ - 1e-9 || (done_ && next_percent_ <= 100))) {
    Event e;
    e.kind = EventKind::Progress;
    e.percent = next_percent_;
    e.module = module();
    events.push_back(e);
    next_percent_ += 25;
  }
}

FollowerOutput RouteFollower::step(const core::Pose2& pose, const io::Scan& scan,
                                   const io::Hazards& hazards, core::TimePoint now) {
  FollowerOutput out;
  step(pose, scan, hazards, now, out);
  return out;
}

void RouteFollower::step(const core::Pose2& pose, const io::Scan& scan, const io::Hazards& hazards,
                         core::TimePoint now, FollowerOutput& out) {
  out.events.clear();
  if (done_ || waiting_lift_) {
    out.command = io::DriveCommand::stop();
    return;
  }
  out.command = follower_.step(pose, scan, hazards, now, out.events);
  for (auto& e : out.events) e.module = module();
  if (follower_.reached()) {
    out.command = io::DriveCommand::stop();
    if (leg_ + 1 == route_.legs.size()) {
      done_ = true;
      emit_progress(out.events);
      Event e;
      e.kind = EventKind::GoalReached;
      e.module = module();
      out.events.push_back(e);
      return;
    }
    const HandOver& h = route_.handovers[leg_];
    Event e;
    e.portal_id = h.portal_id;
    if (h.kind == artifacts::PortalKind::Lift) {
      e.kind = EventKind::Lift;
      e.lift = LiftState::WaitAtDoor;
      e.module = module();
      waiting_lift_ = true;
      out.events.push_back(e);
      emit_progress(out.events);
      return;
    }
    done_before_m_ += route_.legs[leg_].length_m;
    ++leg_;
    follower_ = PathFollower(c_, route_.legs[leg_].points, leg_goal_heading(leg_));
    e.kind = EventKind::Portal;
    e.module = module();
    out.events.push_back(e);
  }
  emit_progress(out.events);
}

void RouteFollower::replace_leg_path(std::vector<core::Vec2> path) {
  if (done_ || waiting_lift_) core::fail("route follower: no leg to replace");
  if (path.empty()) core::fail("route follower: an empty replacement path");
  double length = 0.0;
  for (std::size_t i = 1; i < path.size(); ++i) length += norm(path[i] - path[i - 1]);
  RouteLeg& leg = route_.legs[leg_];
  const double travelled = follower_.travelled_m();
  route_.length_m += length - std::max(0.0, leg.length_m - travelled);
  done_before_m_ += travelled;  // driven on this leg; the new leg starts where the robot is
  leg.points = std::move(path);
  leg.length_m = length;
  follower_ = PathFollower(c_, leg.points, leg_goal_heading(leg_));
}

void RouteFollower::lift_arrived() {
  if (!waiting_lift_) core::fail("route follower: lift_arrived() while not waiting for a lift");
  waiting_lift_ = false;
  done_before_m_ += route_.legs[leg_].length_m;
  ++leg_;
  follower_ = PathFollower(c_, route_.legs[leg_].points, leg_goal_heading(leg_));
}

}  // namespace floorcast::nav

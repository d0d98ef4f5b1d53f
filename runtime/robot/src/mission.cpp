#include "floorcast/robot/mission.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <functional>
#include <numbers>

#include "floorcast/core/error.hpp"
#include "floorcast/core/units.hpp"
#include "floorcast/mcl/motion_model.hpp"
#include "floorcast/nav/detour.hpp"
#include "floorcast/robot/scan_motion.hpp"

namespace floorcast::robot {
namespace {

constexpr double kDeg = std::numbers::pi / 180.0;

double ms_between(std::chrono::steady_clock::time_point a,
                  std::chrono::steady_clock::time_point b) {
  return std::chrono::duration<double, std::milli>(b - a).count();
}

// The portal end of `portal_id` in `module`, or null.
const manifest::PortalEnd* portal_end(const manifest::Building& b, const std::string& portal_id,
                                      int module) {
  for (const auto& p : b.portals) {
    if (p.id != portal_id) continue;
    if (p.from.module == module) return &p.from;
    if (p.to.module == module) return &p.to;
  }
  return nullptr;
}

}  // namespace

// ---------------------------------------------------------------------------------------------
// Configuration.

void MissionConfig::validate() const {
  auto positive = [](double v, const char* key) {
    if (!(v > 0) || !std::isfinite(v)) core::fail("run.", key, " = ", v, ": expected > 0");
  };
  if (period <= core::Duration::zero() || period > std::chrono::seconds(1))
    core::fail("run.period_s: expected in (0, 1] s");
  if (scan_silence <= period) core::fail("run.scan_silence_s: expected more than run.period_s");
  if (!(lost_threshold > 0 && lost_threshold < 1))
    core::fail("run.lost_threshold = ", lost_threshold, ": expected in (0, 1)");
  if (lost_scans < 1) core::fail("run.lost_scans = ", lost_scans, ": expected >= 1");
  if (through_scans < 1) core::fail("run.through_scans = ", through_scans, ": expected >= 1");
  if (!(through_share > 0 && through_share <= 1))
    core::fail("run.through_share = ", through_share, ": expected in (0, 1]");
  positive(jump_m, "jump_m");
  positive(jump_rad, "jump_deg");
  if (verify_updates < 0) core::fail("run.verify_updates = ", verify_updates, ": expected >= 0");
  if (relocalize_attempts < 1)
    core::fail("run.relocalize_attempts = ", relocalize_attempts, ": expected >= 1");
  if (tracked_updates_to_trust < 0)
    core::fail("run.tracked_updates_to_trust = ", tracked_updates_to_trust, ": expected >= 0");
  positive(relocalize_turn_radps, "relocalize_turn_radps");
  if (search.stride_m != 0) {
    try {
      search.validate();
    } catch (const core::Error& e) {
      core::fail("run.search_*: ", e.what());
    }
  }
  positive(start_sigma_xy_m, "start_sigma_xy_m");
  positive(start_sigma_theta_rad, "start_sigma_theta_deg");
  positive(resume_min_sigma_xy_m, "resume_min_sigma_xy_m");
  positive(resume_min_sigma_theta_rad, "resume_min_sigma_theta_deg");
  positive(lift_depth_m, "lift_depth_m");
  positive(lift_speed_mps, "lift_speed_mps");
  positive(lift_clear_m, "lift_clear_m");
  if (!(lift_extra_wait_s >= 0)) core::fail("run.lift_extra_wait_s: expected >= 0");
  if (!(lift_ride_s_per_floor >= 0)) core::fail("run.lift_ride_s_per_floor: expected >= 0");
  positive(lift_seed_sigma_xy_m, "lift_seed_sigma_xy_m");
  positive(lift_seed_sigma_theta_rad, "lift_seed_sigma_theta_deg");
  positive(align_tolerance_rad, "align_tolerance_deg");
  if (!(low_battery_fraction >= 0 && low_battery_fraction < 1))
    core::fail("run.low_battery_fraction: expected in [0, 1)");
  if (status_period <= core::Duration::zero()) core::fail("run.status_period_s: expected > 0");
  if (state_period <= core::Duration::zero()) core::fail("run.state_period_s: expected > 0");
  if (status_particles < 1) core::fail("run.status_particles: expected >= 1");
  if (scan_bins < 1) core::fail("run.scan_bins: expected >= 1");
  follower.validate();
}

namespace {

struct FieldDef {
  MissionField doc;
  std::function<void(MissionConfig&, double)> set;
};

const std::vector<FieldDef>& field_defs() {
  static const std::vector<FieldDef> defs = [] {
    std::vector<FieldDef> d;
    auto add = [&](std::string key, std::string unit, std::string meaning,
                   std::function<void(MissionConfig&, double)> set) {
      d.push_back({{std::move(key), std::move(unit), std::move(meaning)}, std::move(set)});
    };
    auto dur = [](double s) {
      return std::chrono::duration_cast<core::Duration>(core::seconds(s));
    };
    add("period_s", "s", "one cycle (0.1: 10 Hz)",
        [dur](MissionConfig& c, double v) { c.period = dur(v); });
    add("scan_silence_s", "s", "no scan this long: the LIDAR is silent, the robot stops",
        [dur](MissionConfig& c, double v) { c.scan_silence = dur(v); });
    add("lost_threshold", "1", "the filter's lost value above this counts as a lost scan",
        [](MissionConfig& c, double v) { c.lost_threshold = v; });
    add("lost_scans", "scans", "consecutive lost scans that stop and relocalize the robot",
        [](MissionConfig& c, double v) { c.lost_scans = int(v); });
    add("through_share", "1", "beams reaching beyond the map's walls: above this share, lost",
        [](MissionConfig& c, double v) { c.through_share = v; });
    add("through_scans", "scans", "consecutive scans above through_share that mean lost",
        [](MissionConfig& c, double v) { c.through_scans = int(v); });
    add("jump_m", "m", "an estimate this far from where odometry carries the last one: lost",
        [](MissionConfig& c, double v) { c.jump_m = v; });
    add("jump_deg", "deg", "... or turned this much more than odometry says: lost",
        [](MissionConfig& c, double v) { c.jump_rad = v * kDeg; });
    add("verify_updates", "updates", "a converged relocalization is accepted after this many",
        [](MissionConfig& c, double v) { c.verify_updates = int(v); });
    add("relocalize_attempts", "1",
        "failed relocalizations in a row before the robot asks for its pose",
        [](MissionConfig& c, double v) { c.relocalize_attempts = int(v); });
    add("tracked_updates_to_trust", "updates",
        "a loss sooner than this after a relocalization counts as its failure",
        [](MissionConfig& c, double v) { c.tracked_updates_to_trust = int(v); });
    add("relocalize_turn_radps", "rad/s", "turn rate on the spot during global localization",
        [](MissionConfig& c, double v) { c.relocalize_turn_radps = v; });
    add("search_stride_m", "m",
        "global localization: lattice spacing of the place search (0: a uniform cloud)",
        [](MissionConfig& c, double v) { c.search.stride_m = v; });
    add("search_hypotheses", "1", "global localization: distinct poses the place search keeps",
        [](MissionConfig& c, double v) { c.search.hypotheses = int(v); });
    add("start_sigma_xy_m", "m", "--start: standard deviation of x and y",
        [](MissionConfig& c, double v) { c.start_sigma_xy_m = v; });
    add("start_sigma_theta_deg", "deg", "--start: standard deviation of the heading",
        [](MissionConfig& c, double v) { c.start_sigma_theta_rad = v * kDeg; });
    add("resume_min_sigma_xy_m", "m", "--resume: the stored x, y deviation, at least this",
        [](MissionConfig& c, double v) { c.resume_min_sigma_xy_m = v; });
    add("resume_min_sigma_theta_deg", "deg", "--resume: the stored heading deviation, at least",
        [](MissionConfig& c, double v) { c.resume_min_sigma_theta_rad = v * kDeg; });
    add("lift_depth_m", "m", "driven into the lift car past the door line, and back out",
        [](MissionConfig& c, double v) { c.lift_depth_m = v; });
    add("lift_speed_mps", "m/s", "speed into and out of the car (odometry only)",
        [](MissionConfig& c, double v) { c.lift_speed_mps = v; });
    add("lift_clear_m", "m", "the car's doorway is open when the nearest return ahead is farther",
        [](MissionConfig& c, double v) { c.lift_clear_m = v; });
    add("lift_ride_s_per_floor", "s", "waiting in the car per floor travelled",
        [](MissionConfig& c, double v) { c.lift_ride_s_per_floor = v; });
    add("lift_extra_wait_s", "s", "waiting in the car on top of the ride",
        [](MissionConfig& c, double v) { c.lift_extra_wait_s = v; });
    add("lift_seed_sigma_xy_m", "m", "after a ride: the re-seeded cloud's x, y deviation",
        [](MissionConfig& c, double v) { c.lift_seed_sigma_xy_m = v; });
    add("lift_seed_sigma_theta_deg", "deg", "after a ride: the re-seeded cloud's heading deviation",
        [](MissionConfig& c, double v) { c.lift_seed_sigma_theta_rad = v * kDeg; });
    add("align_tolerance_deg", "deg", "facing the lift door within this before entering",
        [](MissionConfig& c, double v) { c.align_tolerance_rad = v * kDeg; });
    add("low_battery_fraction", "1", "announce a low battery below this share of the capacity",
        [](MissionConfig& c, double v) { c.low_battery_fraction = v; });
    add("status_period_s", "s", "the status board (console) is published this often",
        [dur](MissionConfig& c, double v) { c.status_period = dur(v); });
    add("state_period_s", "s", "the state file is written this often",
        [dur](MissionConfig& c, double v) { c.state_period = dur(v); });
    add("status_particles", "particles", "the most particles one status carries",
        [](MissionConfig& c, double v) { c.status_particles = int(v); });
    add("scan_bins", "bins", "irregular (RPLIDAR) scans are binned to this many bearings",
        [](MissionConfig& c, double v) { c.scan_bins = int(v); });
    add("max_v_mps", "m/s", "the follower's top speed (nav FollowerConfig)",
        [](MissionConfig& c, double v) { c.follower.max_v_mps = v; });
    add("max_omega_radps", "rad/s", "the follower's top turn rate",
        [](MissionConfig& c, double v) { c.follower.max_omega_radps = v; });
    add("goal_tolerance_m", "m", "the follower's goal (and portal) tolerance",
        [](MissionConfig& c, double v) { c.follower.goal_tolerance_m = v; });
    add("robot_radius_m", "m", "the follower's robot radius (obstacle stop, VFH+)",
        [](MissionConfig& c, double v) { c.follower.robot_radius_m = v; });
    return d;
  }();
  return defs;
}

}  // namespace

const std::vector<MissionField>& mission_config_fields() {
  static const std::vector<MissionField> fields = [] {
    std::vector<MissionField> f;
    for (const auto& d : field_defs()) f.push_back(d.doc);
    return f;
  }();
  return fields;
}

void apply_mission_override(MissionConfig& config, std::string_view assignment) {
  const auto eq = assignment.find('=');
  if (eq == std::string_view::npos || assignment.substr(0, 4) != "run.")
    core::fail("--set '", assignment, "': expected run.KEY=VALUE");
  const std::string_view key = assignment.substr(4, eq - 4);
  for (const auto& d : field_defs()) {
    if (d.doc.key != key) continue;
    // A key in m, deg, s, m/s or rad/s also takes a value with a unit of its kind (30cm,
    // 0.2rad, 500ms, 200mm/s, 30deg/s), the convention of --set on the localization keys and
    // of every tool's options (core::parse_in_unit, docs/conventions.md); a bare number stays
    // in the key's unit, and a count or a share takes a bare number only.
    d.set(config, core::parse_in_unit(assignment.substr(eq + 1), d.doc.unit,
                                      core::str_cat("--set run.", key)));
    return;
  }
  core::fail("--set run.", key, ": unknown key (docs/parameters.md#run lists them)");
}

// ---------------------------------------------------------------------------------------------
// The mission.

Mission::Mission(MissionParts parts, const manifest::Building& building,
                 const nav::RouteGraph& graph, ModuleTables& tables, MissionConfig config)
    : parts_(parts),
      building_(building),
      graph_(graph),
      tables_(tables),
      config_(std::move(config)),
      scan_(config_.max_beams),
      spare_(config_.max_beams),
      wall_beams_(config_.scan_bins) {
  config_.validate();
  if (config_.search.stride_m != 0) search_.emplace(config_.search);
  for (const manifest::PortalSpec& p : building_.portals)
    for (const manifest::PortalEnd* end : {&p.from, &p.to}) {
      if (end->module < 0) continue;
      if (std::size_t(end->module) >= openings_.size())
        openings_.resize(std::size_t(end->module) + 1);
      openings_[std::size_t(end->module)].push_back({end->a, end->b});
    }
  out_.events.reserve(16);
  status_.particles.reserve(std::size_t(config_.status_particles));
  status_.scan.reserve(config_.max_beams);
  status_.path.reserve(512);
  status_.message.reserve(sizeof text_);
  last_message_.reserve(sizeof text_);
  scan_record_.ranges.reserve(
      std::max<std::size_t>(config_.max_beams, std::size_t(config_.scan_bins)));
}

RunState Mission::state() const {
  if ((!first_cycle_ && !base_ok_) || scan_silent_) return RunState::fault;
  if (operator_stopped_) return RunState::stopped;
  switch (mode_) {
    case Mode::idle:
      return RunState::idle;
    case Mode::localizing:
      return RunState::localizing;
    case Mode::ready:
      return RunState::ready;
    case Mode::driving:
      return RunState::driving;
    case Mode::lift:
      return RunState::lift;
    case Mode::lost:
      return RunState::lost;
    case Mode::arrived:
      return RunState::arrived;
  }
  return RunState::fault;
}

RobotState Mission::robot_state() const {
  RobotState s;
  s.module = module();
  s.pose = pose_now_;
  s.covariance = covariance_;
  s.t_s = now_s();
  return s;
}

void Mission::say(Cue cue, const char* text) {
  last_message_.assign(text);
  parts_.cues.play(cue, last_message_);
}

void Mission::event(const char* kind, const char* detail) {
  if (parts_.events) parts_.events->event(now_s(), kind, detail);
}

void Mission::set_module_record() {
  if (!parts_.record || module() == recorded_module_) return;
  recorded_module_ = module();
  parts_.record->write(logs::ModuleRecord{now_, recorded_module_});
}

// ----- starting points -----

void Mission::seed_fresh() {
  if (stranded_) last_message_.clear();
  stranded_ = false;
  fresh_cloud_ = true;
  have_pose_ = true;
  lost_count_ = 0;
  through_count_ = 0;
  scan_updates_ = true;
  if (base_ok_) {
    cloud_odom_ = est_odom_ = odom_now_;
    odom_pending_ = false;
  } else {
    odom_pending_ = true;  // the first valid odometry becomes the reference
  }
  set_module_record();
}

void Mission::start_at(int module, const core::Pose2& pose, const Eigen::Matrix3d& covariance) {
  ModuleMap& m = tables_.switch_to(module);
  m.localizer.filter().init_gaussian(pose, covariance);
  follower_.reset();
  seed_fresh();
  rejections_ = 0;
  tracked_since_accept_ = config_.tracked_updates_to_trust;  // a given pose is trusted
  est_pose_ = pose_now_ = pose;
  covariance_ = covariance;
  mode_ = Mode::ready;
  std::snprintf(text_, sizeof text_, "module %d %.3f %.3f %.4f", module, pose.x, pose.y,
                pose.theta);
  event("start_pose", text_);
  if (goal_) plan_route();
}

void Mission::start_at(int module, const core::Pose2& pose) {
  const double sxy = config_.start_sigma_xy_m, st = config_.start_sigma_theta_rad;
  start_at(module, pose, Eigen::Vector3d(sxy * sxy, sxy * sxy, st * st).asDiagonal());
}

void Mission::resume_from(const RobotState& s) {
  Eigen::Matrix3d c = s.covariance;
  const double vxy = config_.resume_min_sigma_xy_m * config_.resume_min_sigma_xy_m;
  const double vt = config_.resume_min_sigma_theta_rad * config_.resume_min_sigma_theta_rad;
  c(0, 0) = std::max(c(0, 0), vxy);
  c(1, 1) = std::max(c(1, 1), vxy);
  c(2, 2) = std::max(c(2, 2), vt);
  start_at(s.module, s.pose, c);
}

void Mission::start_global(int module) {
  tables_.switch_to(module);
  rejections_ = 0;
  follower_.reset();
  begin_global(Mode::localizing);
}

void Mission::begin_global(Mode mode) {
  verifying_ = false;
  // The uniform cloud stands until the next scan, which the place search then seeds from.
  tables_.current().localizer.filter().init_global();
  search_pending_ = search_.has_value();
  seed_fresh();
  mode_ = mode;
  follower_.reset();
  est_pose_ = pose_now_ = tables_.current().localizer.filter().estimate().pose;
}

void Mission::set_goal(nav::ModulePoint goal) {
  goal_ = goal;
  announced_percent_ = 0;
  if (have_pose_ && (mode_ == Mode::ready || mode_ == Mode::driving || mode_ == Mode::arrived))
    plan_route();
}

void Mission::request_stop() {
  if (operator_stopped_) return;
  operator_stopped_ = true;
  say(Cue::stopped, "stopped");
  event("stopped", "operator");
}

void Mission::request_resume() {
  if (!operator_stopped_) return;
  operator_stopped_ = false;
  event("resumed", "operator");
}

void Mission::take_requests() {
  Request r;
  while (parts_.board.take_request(r)) {
    try {
      switch (r.kind) {
        case Request::Kind::set_start:
          start_at(r.module, r.pose);
          break;
        case Request::Kind::global:
          start_global(r.module);
          break;
        case Request::Kind::set_goal:
          set_goal({r.module, r.pose.position()});
          break;
        case Request::Kind::stop:
          request_stop();
          break;
        case Request::Kind::resume:
          request_resume();
          break;
      }
    } catch (const core::Error& e) {
      // An operator's request that cannot be met (an unknown module, a goal off the mesh)
      // is refused with the reason; the run goes on.
      last_message_.assign(e.what());
      event("refused", e.what());
    }
  }
}

// ----- the cycle -----

void Mission::step() {
  try {
    cycle();
  } catch (...) {
    // A fatal error stops the robot first (issue 12); the caller saves the state and exits.
    command_ = io::DriveCommand::stop();
    try {
      parts_.drive.drive(command_);
    } catch (...) {
    }
    throw;
  }
}

void Mission::cycle() {
  const auto c0 = std::chrono::steady_clock::now();
  now_ = parts_.clock.now();
  if (first_cycle_) {
    first_cycle_ = false;
    started_ = now_;
    last_scan_at_ = now_;
    next_status_ = now_;
    next_state_ = now_ + config_.state_period;
  }
  ++stats_.cycles;
  take_requests();

  // Sensors: the base.
  base_ = parts_.base.poll();
  if (base_.valid) {
    odom_now_ = base_.odometry;
    const core::TimePoint t = base_.stamp == core::TimePoint{} ? now_ : base_.stamp;
    odom_[odom_head_] = {t, base_.odometry};
    odom_head_ = (odom_head_ + 1) % kOdomRing;
    odom_count_ = std::min(odom_count_ + 1, kOdomRing);
    if (odom_pending_) {
      cloud_odom_ = est_odom_ = odom_now_;
      odom_pending_ = false;
    }
  }
  if (base_.valid != base_ok_) {
    if (base_.valid && base_seen_) event("roomba", "back");
    if (!base_.valid) event("roomba", base_seen_ ? "lost" : "waiting");
  }
  base_ok_ = base_.valid;
  base_seen_ = base_seen_ || base_.valid;
  if (base_ok_) check_battery();
  const auto c1 = std::chrono::steady_clock::now();

  // The LIDAR: the newest scan that has arrived, without waiting.
  const bool scan = take_scan();
  if (scan) {
    ++stats_.scans;
    last_scan_at_ = now_;
    compensate_scan_motion();
    if (scan_silent_) {
      scan_silent_ = false;
      event("resumed", "lidar");
    }
  } else {
    ++stats_.no_scan_cycles;
    if (!scan_silent_ && now_ - last_scan_at_ > config_.scan_silence) {
      scan_silent_ = true;
      std::snprintf(text_, sizeof text_, "no scan for %.2f s",
                    core::to_seconds(now_ - last_scan_at_));
      event("no_scan", text_);
    }
  }
  const auto c2 = std::chrono::steady_clock::now();

  localize(scan);
  const auto c3 = std::chrono::steady_clock::now();

  navigate(scan);
  parts_.drive.drive(command_);
  const auto c4 = std::chrono::steady_clock::now();

  record(scan);
  times_.sensors_ms = ms_between(c0, c1);
  times_.lidar_ms = ms_between(c1, c2);
  times_.localization_ms = ms_between(c2, c3);
  times_.navigation_ms = ms_between(c3, c4);
  times_.total_ms = ms_between(c0, c4);
  stats_.max_cycle_ms = std::max(stats_.max_cycle_ms, times_.total_ms);
  if (parts_.telemetry) parts_.telemetry->cycle(now_s(), times_, scan, updated_, module());
  if (parts_.track && localized()) parts_.track->row(now_s(), module(), pose_now_);
  if (now_ >= next_status_) {
    publish_status();
    next_status_ = now_ + config_.status_period;
  }
  if (now_ >= next_state_) {
    save_state();
    next_state_ = now_ + config_.state_period;
  }
}

bool Mission::take_scan() {
  bool got = false;
  // Drain what has queued up (at most a few): the newest is the one to use.
  for (int i = 0; i < 4 && parts_.scans.next(now_, spare_); ++i) {
    std::swap(scan_, spare_);
    got = true;
  }
  have_scan_ = have_scan_ || got;
  return got;
}

core::Pose2 Mission::odometry_at(core::TimePoint t) const {
  if (odom_count_ == 0) return odom_now_;
  // Newest first: the samples at or before and after t.
  const OdomSample* after = nullptr;
  for (std::size_t k = 0; k < odom_count_; ++k) {
    const OdomSample& s = odom_[(odom_head_ + kOdomRing - 1 - k) % kOdomRing];
    if (s.t <= t) {
      if (!after || after->t == s.t) return s.pose;
      const double f = core::to_seconds(t - s.t) / core::to_seconds(after->t - s.t);
      const double dth = core::wrap_angle(after->pose.theta - s.pose.theta);
      return {s.pose.x + f * (after->pose.x - s.pose.x), s.pose.y + f * (after->pose.y - s.pose.y),
              core::wrap_angle(s.pose.theta + f * dth)};
    }
    after = &s;
  }
  return after->pose;  // older than every sample: the oldest
}

// The scan as if measured at its stamp (robot/scan_motion.hpp): the revolution time is the
// spacing of consecutive stamps, kept through a dropped revolution (a gap of two or more) and
// unknown before the second scan, which is then used as it came.
void Mission::compensate_scan_motion() {
  const core::Duration gap = scan_.stamp - prev_scan_stamp_;
  const bool first = prev_scan_stamp_ == core::TimePoint{};
  prev_scan_stamp_ = scan_.stamp;
  if (first || gap <= core::Duration::zero()) return;
  if (revolution_ == core::Duration::zero() || gap < revolution_ * 3 / 2) revolution_ = gap;
  // Slower than 3 revolutions a second, the spacing is more likely lost revolutions than one.
  if (revolution_ > std::chrono::milliseconds(330) || odom_count_ == 0 || !tables_.has_current())
    return;
  const mcl::SensorConfig& sc = tables_.current().localizer.filter().config().sensor;
  const core::Pose2 end = odometry_at(scan_.stamp);
  const core::Pose2 start = odometry_at(scan_.stamp - revolution_);
  compensate_motion(scan_, end.between(start), {sc.mount_x_m, sc.mount_y_m, sc.mount_yaw_rad});
}

void Mission::localize(bool scan) {
  updated_ = false;
  if (!have_pose_ || !base_ok_ || odom_pending_) return;
  mcl::ParticleFilter& f = tables_.current().localizer.filter();
  if (!scan_updates_) {  // inside the lift car: the motion model only
    f.predict(mcl::OdometryDelta::between(cloud_odom_, odom_now_,
                                          f.config().motion.min_translation_for_heading_m));
    f.compute_estimate();
    cloud_odom_ = est_odom_ = odom_now_;
    est_pose_ = pose_now_ = f.estimate().pose;
    covariance_ = f.estimate().covariance;
    return;
  }
  if (scan) {
    const core::Pose2 odo = odometry_at(scan_.stamp);
    if (search_pending_) search_places(odo);
    if (fresh_cloud_) {
      // A new cloud has no odometry reference in the filter (its first update takes the one it
      // is given): move it by what the base did since it was seeded.
      f.predict(mcl::OdometryDelta::between(cloud_odom_, odo,
                                            f.config().motion.min_translation_for_heading_m));
      fresh_cloud_ = false;
    }
    // Where odometry alone carries the last estimate: the yardstick of a jump.
    const core::Pose2 carried = est_pose_.compose(est_odom_.between(odo));
    if (mode_ == Mode::ready || mode_ == Mode::driving || mode_ == Mode::arrived) {
      if (crossed_door_off_route(est_pose_, carried)) return;  // updates in the next module
    }
    const Estimate e = tables_.current().localizer.update(odo, scan_);
    const double jump_m = std::hypot(e.pose.x - carried.x, e.pose.y - carried.y);
    const double jump_rad = std::abs(core::wrap_angle(e.pose.theta - carried.theta));
    est_pose_ = e.pose;
    est_odom_ = odo;
    covariance_ = e.covariance;
    lost_ = e.lost;
    updated_ = e.updated;
    check_walls(e.pose);
    if (e.updated) {
      ++stats_.updates;
      cloud_odom_ = odo;
      if (parts_.record)
        parts_.record->write(logs::EstimateRecord{e.stamp, e.pose, e.covariance(0, 0),
                                                  e.covariance(0, 1), e.covariance(1, 1),
                                                  e.covariance(2, 2), e.lost});
    }
    if (mode_ == Mode::localizing || mode_ == Mode::lost) {
      if (e.updated && !f.global_mode() && !stranded_) verify(jump_m, jump_rad);
    } else if (mode_ == Mode::ready || mode_ == Mode::driving || mode_ == Mode::arrived) {
      check_lost(e.updated, jump_m, jump_rad);
    }
  }
  pose_now_ = est_pose_.compose(est_odom_.between(odom_now_));
}

// The check of the pose against the walls (robot/scan_agreement.hpp), on every scan and every
// beam of it (the scan as the localizer bins it, at most scan_bins bearings): the estimate of an
// update, or the last one carried by odometry when the motion gate passed the scan by, so that
// a robot standing still after a kidnap is checked too. A scan with no beam to compare (the
// LIDAR outside the module's free space, as for a cycle or two at a door, the cloud carried
// into the next module's frame ahead of the robot) says nothing and leaves the count as it is.
void Mission::check_walls(const core::Pose2& pose) {
  mcl::ParticleFilter& f = tables_.current().localizer.filter();
  const mcl::SensorConfig& sc = f.config().sensor;
  mcl::SensorConfig every = sc;
  every.beams = int(wall_beams_.bearing_rad.size());
  mcl::select_beams(tables_.current().localizer.view_of(scan_), every, wall_beams_);
  AgreementConfig ac;
  ac.mount_x_m = sc.mount_x_m;
  ac.mount_y_m = sc.mount_y_m;
  ac.max_range_m = sc.max_range_m;
  if (std::size_t(module()) < openings_.size()) ac.openings = openings_[std::size_t(module())];
  const ScanAgreement a = scan_agreement(tables_.current().table.view(), pose, wall_beams_, ac);
  if (a.usable == 0) return;
  through_ = a.through_share();
  through_count_ = through_ > config_.through_share ? through_count_ + 1 : 0;
}

void Mission::check_lost(bool updated, double jump_m, double jump_rad) {
  const bool through = through_count_ >= config_.through_scans;
  if (!updated && !through) return;
  if (updated) {
    ++tracked_since_accept_;
    lost_count_ = lost_ > config_.lost_threshold ? lost_count_ + 1 : 0;
  }
  const bool jumped = updated && (jump_m > config_.jump_m || jump_rad > config_.jump_rad);
  if (lost_count_ < config_.lost_scans && !jumped && !through) {
    if (through_count_ == 0)
      stats_.max_through_share = std::max(stats_.max_through_share, through_);
    if (updated && lost_count_ == 0 && through_count_ == 0)
      clean_fit_ = tables_.current().localizer.filter().w_slow();
    return;
  }
  ++stats_.lost_events;
  say(Cue::lost, "lost");
  if (jumped)
    std::snprintf(text_, sizeof text_, "estimate jumped %.2f m, %.0f deg at module %d %.2f %.2f",
                  jump_m, jump_rad / kDeg, module(), pose_now_.x, pose_now_.y);
  else if (through)
    std::snprintf(text_, sizeof text_,
                  "%.0f %% of the beams pass through walls at module %d %.2f %.2f", 100 * through_,
                  module(), pose_now_.x, pose_now_.y);
  else
    std::snprintf(text_, sizeof text_, "lost %.2f at module %d %.2f %.2f (%.0f %% through walls)",
                  lost_, module(), pose_now_.x, pose_now_.y, 100 * through_);
  event("lost", text_);
  // The tracking's fit before the loss, which the relocalized cloud is measured against once
  // accepted (verify()). A loss soon after an accepted relocalization keeps the older one.
  if ((tracked_since_accept_ >= config_.tracked_updates_to_trust || !tracked_fit_) &&
      clean_fit_ > 0)
    tracked_fit_ = clean_fit_;
  // A loss right after a relocalization says that relocalization was wrong.
  if (tracked_since_accept_ >= config_.tracked_updates_to_trust)
    rejections_ = 0;
  else if (++rejections_ >= config_.relocalize_attempts) {
    give_up();
    return;
  }
  begin_global(Mode::lost);
}

// The global localization's first scan: the cloud is drawn around the best poses of the
// exhaustive search (mcl/place_search.hpp) at the scan's time, so it needs no odometry since
// it was seeded.
void Mission::search_places(const core::Pose2& odo) {
  search_pending_ = false;
  MclLocalizer& localizer = tables_.current().localizer;
  const auto seeds = localizer.filter().init_global(localizer.view_of(scan_), *search_);
  fresh_cloud_ = false;
  cloud_odom_ = odo;
  if (seeds.empty()) return;
  const core::Pose2& b = seeds.front().pose;
  std::snprintf(text_, sizeof text_, "%zu poses scored, best module %d %.2f %.2f %.1f deg",
                search_->scored(), module(), b.x, b.y, b.theta / kDeg);
  event("place_search", text_);
}

// A converged global localization on probation: the converged cloud must hold for
// run.verify_updates updates without its estimate jumping before the robot trusts it; a cloud
// that collapsed early onto a look-alike place usually leaps to the right one within a turn on
// the spot, and the global localization then starts again.
void Mission::verify(double jump_m, double jump_rad) {
  mcl::ParticleFilter& f = tables_.current().localizer.filter();
  if (!verifying_) {
    verifying_ = true;
    verify_left_ = config_.verify_updates;
    // The uniform cloud's averages say nothing of the converged one's fit: without this the
    // slow average keeps the uniform cloud's poor fit and the lost value reads 0 for hundreds
    // of updates, so that a second kidnap would go unnoticed. They continue from the
    // tracking's before the loss (its slow average is the fit of hundreds of scans here; both
    // set to it: "fits as usual"). With none (a global start) they restart from the next scan,
    // whose fit then stands for the usual one until the slow average has learnt better (its
    // rate is alpha_slow: hundreds of updates).
    if (tracked_fit_)
      f.restore_recovery_history(*tracked_fit_, *tracked_fit_);
    else
      f.forget_recovery_history();
    if (verify_left_ == 0) converged();
    return;
  }
  const bool jumped = jump_m > config_.jump_m || jump_rad > config_.jump_rad;
  if (jumped) {
    std::snprintf(text_, sizeof text_, "rejected: the estimate jumped %.2f m, %.0f deg", jump_m,
                  jump_rad / kDeg);
    reject(text_);
    return;
  }
  if (--verify_left_ > 0) return;
  if (through_count_ >= config_.through_scans) {
    std::snprintf(text_, sizeof text_,
                  "rejected: module %d %.2f %.2f, %.0f %% of the beams pass through walls",
                  module(), est_pose_.x, est_pose_.y, 100 * through_);
    reject(text_);
    return;
  }
  verifying_ = false;
  converged();
}

void Mission::reject(const char* why) {
  event("relocalizing", why);
  if (++rejections_ >= config_.relocalize_attempts) {
    give_up();
    return;
  }
  begin_global(mode_);
}

// Turning on the spot found no pose that holds: stand still and ask (the console's start pose,
// or a new `floorcast run --start`); driving on a guess would be worse than waiting.
void Mission::give_up() {
  verifying_ = false;
  stranded_ = true;
  mode_ = Mode::lost;
  follower_.reset();
  say(Cue::lost, "lost");
  std::snprintf(text_, sizeof text_,
                "%d attempts in module %d found no pose that holds: set the pose (console or "
                "--start)",
                rejections_, module());
  event("relocalization_failed", text_);
  last_message_.assign(text_);  // what the console shows until a pose is given
}

void Mission::converged() {
  tracked_since_accept_ = 0;
  const bool was_lost = mode_ == Mode::lost;
  mode_ = Mode::ready;
  lost_count_ = 0;
  through_count_ = 0;
  std::snprintf(text_, sizeof text_, "module %d %.2f %.2f %.1f deg", module(), est_pose_.x,
                est_pose_.y, est_pose_.theta / kDeg);
  if (was_lost) {
    say(Cue::relocalized, "relocalized");
    event("relocalized", text_);
  } else {
    event("localized", text_);
  }
  if (goal_) plan_route();
}

void Mission::plan_route() {
  try {
    nav::Route route = graph_.plan({module(), pose_now_.position()}, *goal_);
    follower_.emplace(config_.follower, std::move(route));
  } catch (const core::Error& e) {
    follower_.reset();
    mode_ = Mode::ready;
    last_message_.assign(e.what());
    event("blocked", e.what());
    return;
  }
  const bool first = !started_route_;
  started_route_ = true;
  mode_ = Mode::driving;
  if (first) say(Cue::start, "starting");
  std::snprintf(text_, sizeof text_, "%.2f m to module %d (%.2f, %.2f)%s",
                follower_->route().length_m, goal_->module, goal_->p.x, goal_->p.y,
                first ? "" : " replanned");
  event("start", text_);
  on_leg_change();
}

void Mission::on_leg_change() {
  if (!follower_) return;
  const auto& legs = follower_->route().legs;
  const std::size_t leg = follower_->leg();
  // The next leg starts at its entry door: the table round it is read ahead with the open.
  if (leg + 1 < legs.size())
    tables_.prepare(legs[leg + 1].module, legs[leg + 1].points.empty()
                                              ? std::nullopt
                                              : std::optional(legs[leg + 1].points.front()));
}

void Mission::check_battery() {
  if (battery_warned_ || base_.battery.capacity_mah <= 0) return;
  if (base_.battery.fraction() >= config_.low_battery_fraction) return;
  battery_warned_ = true;
  say(Cue::low_battery, "battery low");
  std::snprintf(text_, sizeof text_, "%.0f %% (%.2f V)", 100 * base_.battery.fraction(),
                base_.battery.voltage_v);
  event("low_battery", text_);
}

// ----- navigation -----

void Mission::navigate(bool scan) {
  command_ = io::DriveCommand::stop();
  if (!base_ok_ || scan_silent_ || operator_stopped_) return;
  switch (mode_) {
    case Mode::idle:
    case Mode::ready:
    case Mode::arrived:
      return;
    case Mode::localizing:
    case Mode::lost:
      if (!stranded_) command_ = {0.0, config_.relocalize_turn_radps};
      return;
    case Mode::driving:
      drive_route();
      return;
    case Mode::lift:
      drive_lift(scan);
      return;
  }
}

void Mission::drive_route() {
  if (!follower_) {
    mode_ = Mode::ready;
    return;
  }
  follower_->step(pose_now_, scan_, base_.hazards, now_, out_);
  command_ = out_.command;
  for (const nav::Event& e : out_.events) {
    switch (e.kind) {
      case nav::EventKind::Progress:
        if (e.percent >= 100) break;  // the arrival says it
        // A replanned route counts from 0 again: each milestone is announced once per goal.
        if (e.percent <= announced_percent_) break;
        announced_percent_ = e.percent;
        say(e.percent == 25   ? Cue::progress_25
            : e.percent == 50 ? Cue::progress_50
                              : Cue::progress_75,
            e.percent == 25   ? "25 percent"
            : e.percent == 50 ? "50 percent"
                              : "75 percent");
        std::snprintf(text_, sizeof text_, "%d", e.percent);
        event("progress", text_);
        break;
      case nav::EventKind::GoalReached:
        mode_ = Mode::arrived;
        command_ = io::DriveCommand::stop();
        say(Cue::arrived, "arrived");
        std::snprintf(text_, sizeof text_, "module %d %.2f %.2f", module(), pose_now_.x,
                      pose_now_.y);
        event("arrived", text_);
        break;
      case nav::EventKind::Portal:
        cross_door(e.portal_id);
        break;
      case nav::EventKind::Lift:
        enter_lift_wait(e.portal_id);
        break;
      case nav::EventKind::Blocked:
        std::snprintf(text_, sizeof text_, "%.2f %.2f", e.where.x, e.where.y);
        event("blocked", text_);
        go_around();
        break;
      case nav::EventKind::ObstacleStop:
      case nav::EventKind::Bump:
        break;
    }
  }
}

void Mission::go_around() {
  // Something the map does not hold stands in the way (or the map's walls are closer than the
  // mesh promised): first a detour on a fine grid round what the scan shows, joining the path
  // ahead inside a window (nav::plan_detour); when none joins, a fresh route from where the
  // robot stands (it may have been pushed off its corridor). Only when neither exists is the
  // user told the way is blocked; the follower reports again if it stays so. The detour and
  // the route allocate: they happen on a blockage, not per cycle.
  ++stats_.replans;
  if (scan_.size() > 0) {
    nav::DetourConfig d;
    d.robot_radius_m = config_.follower.robot_radius_m;
    d.inflate_m = config_.follower.robot_radius_m + config_.follower.stop_margin_m;
    d.lidar_mount = config_.follower.lidar_mount;
    if (auto path = nav::plan_detour(graph_.planner(module()), pose_now_, scan_,
                                     follower_->leg_path_ahead(), d)) {
      follower_->replace_leg_path(std::move(*path));
      event("detour", text_);
      return;
    }
  }
  try {
    nav::Route route = graph_.plan({module(), pose_now_.position()}, *goal_);
    if (route.legs.front().module == module()) {
      follower_.emplace(config_.follower, std::move(route));
      event("replanned", text_);
      on_leg_change();
      return;
    }
  } catch (const core::Error&) {
    // No route from here either: say so below, and keep trying on the next report.
  }
  say(Cue::blocked, "the way is blocked");
}

void Mission::cross_door(const std::string& portal_id) {
  // The follower has moved on to the next leg: handovers[leg - 1] is the door just reached.
  const std::size_t leg = follower_->leg();
  const nav::HandOver& h = follower_->route().handovers.at(leg - 1);
  const core::Vec2 d = graph_.to_module_frame({0, 0}, h.from_module, h.to_module);
  carry_cloud(h.to_module, {d.x, d.y, 0.0}, portal_id);
  on_leg_change();
}

void Mission::carry_cloud(int to_module, const core::Pose2& change, const std::string& portal_id) {
  // Bring the cloud to now (it sits at the last update's odometry), then carry it over.
  mcl::ParticleFilter& f = tables_.current().localizer.filter();
  f.predict(mcl::OdometryDelta::between(cloud_odom_, odom_now_,
                                        f.config().motion.min_translation_for_heading_m));
  const auto t0 = std::chrono::steady_clock::now();
  tables_.carry_to(to_module, change);
  stats_.last_switch_ms = ms_between(t0, std::chrono::steady_clock::now());
  fresh_cloud_ = true;
  cloud_odom_ = est_odom_ = odom_now_;
  est_pose_ = pose_now_ = change.compose(pose_now_);
  ++stats_.portals;
  std::snprintf(text_, sizeof text_, "%s to module %d (%.2f ms)", portal_id.c_str(), to_module,
                stats_.last_switch_ms);
  event("portal", text_);
  set_module_record();
}

// A door the estimate passed through off the route: the base drove on while the runtime could
// not see it (a Roomba in Safe mode keeps its last drive command when the serial port vanishes;
// odometry brings the motion when it comes back) or was pushed through. The cloud is carried
// into the module beyond, as at a door of the route, and the route is planned again from there
// (an estimate left behind in this module's frame, outside its map, finds only the poses inside
// and jumps back to the wrong side of the door: issue 12's port-drop test).
bool Mission::crossed_door_off_route(const core::Pose2& from, const core::Pose2& to) {
  // > 0 when p lies left of a -> b.
  const auto side = [](core::Vec2 a, core::Vec2 b, core::Vec2 p) {
    return core::cross(b - a, p - a);
  };
  const core::Vec2 p = from.position(), q = to.position();
  // A module's doors lie on its edge, its map on their inner side: the side of its grid's
  // centre. Only a step from that side to the other leaves the module (the step into it right
  // after a door of the route, which the follower hands over a little before the line, does not).
  const core::GridGeometry& g = tables_.current().table.view().geometry();
  const core::Vec2 centre{g.origin_m().x + g.width_m() / 2, g.origin_m().y + g.height_m() / 2};
  for (const manifest::PortalSpec& portal : building_.portals) {
    if (portal.kind != artifacts::PortalKind::Door) continue;
    const bool forward = portal.from.module == module();
    if (!forward && portal.to.module != module()) continue;
    const manifest::PortalEnd& here = forward ? portal.from : portal.to;
    const manifest::PortalEnd& there = forward ? portal.to : portal.from;
    if (there.module < 0) continue;
    // The step from -> to crosses the door's segment (strictly: both ends on opposite sides),
    // from the module's side.
    const double sp = side(here.a, here.b, p), sq = side(here.a, here.b, q);
    if (sp * sq >= 0 || sp * side(here.a, here.b, centre) <= 0 ||
        side(p, q, here.a) * side(p, q, here.b) >= 0)
      continue;
    const core::Vec2 d = graph_.to_module_frame({0, 0}, module(), there.module);
    pose_now_ = est_pose_.compose(est_odom_.between(odom_now_));  // the estimate carried to now
    carry_cloud(there.module, {d.x, d.y, 0.0}, portal.id);
    if (goal_ && mode_ == Mode::driving) plan_route();
    return true;
  }
  return false;
}

void Mission::enter_lift_wait(const std::string& portal_id) {
  const nav::HandOver& h = follower_->route().handovers.at(follower_->leg());
  const manifest::PortalEnd* end = portal_end(building_, portal_id, h.from_module);
  // Straight through the door: perpendicular to the door segment, on the side away from the
  // module (the hand-over's heading points out of the module, roughly).
  double normal = h.in_from.theta;
  if (end) {
    const core::Vec2 ab = end->b - end->a;
    core::Vec2 n{-ab.y, ab.x};
    if (n.x * std::cos(h.in_from.theta) + n.y * std::sin(h.in_from.theta) < 0) n = {ab.y, -ab.x};
    normal = std::atan2(n.y, n.x);
  }
  lift_normal_ = normal;
  lift_portal_ = portal_id;
  lift_phase_ = LiftPhase::align;
  lift_clear_scans_ = 0;
  mode_ = Mode::lift;
  ++stats_.lifts;
  say(Cue::lift_wait, "waiting for the lift");
  std::snprintf(text_, sizeof text_, "wait %s", portal_id.c_str());
  event("lift", text_);
}

bool Mission::doorway_clear() const {
  // The nearest valid return within 15 degrees of straight ahead (robot frame).
  const double mount_yaw = config_.follower.lidar_mount.theta;
  double nearest = 1e300;
  int seen = 0;
  for (std::size_t i = 0; i < scan_.size(); ++i) {
    const float r = scan_.range_m[i];
    if (!(r > 0) || !std::isfinite(r)) continue;
    if (std::abs(core::wrap_angle(double(scan_.bearing_rad[i]) + mount_yaw)) > 15 * kDeg) continue;
    nearest = std::min(nearest, double(r));
    ++seen;
  }
  return seen > 0 && nearest > config_.lift_clear_m;
}

void Mission::drive_lift(bool scan) {
  // Heading held on odometry while driving blind in the car.
  auto hold = [&](double v) {
    const double err = core::wrap_angle(lift_start_odom_.theta - odom_now_.theta);
    return io::DriveCommand{v, std::clamp(2.0 * err, -0.5, 0.5)};
  };
  const double travelled = norm(odom_now_.position() - lift_start_odom_.position());
  switch (lift_phase_) {
    case LiftPhase::align: {
      const double err = core::wrap_angle(lift_normal_ - pose_now_.theta);
      if (std::abs(err) <= config_.align_tolerance_rad) {
        lift_phase_ = LiftPhase::wait_door;
        return;
      }
      const double w = std::clamp(1.5 * err, -config_.follower.max_omega_radps * 0.5,
                                  config_.follower.max_omega_radps * 0.5);
      command_ = {0.0, std::abs(w) < 0.15 ? std::copysign(0.15, err) : w};
      return;
    }
    case LiftPhase::wait_door:
      if (scan) lift_clear_scans_ = doorway_clear() ? lift_clear_scans_ + 1 : 0;
      if (lift_clear_scans_ < 2) return;
      lift_phase_ = LiftPhase::enter;
      lift_start_odom_ = odom_now_;
      scan_updates_ = false;  // the car is not in any map: odometry only from here
      say(Cue::lift_enter, "entering the lift");
      std::snprintf(text_, sizeof text_, "enter %s", lift_portal_.c_str());
      event("lift", text_);
      command_ = hold(config_.lift_speed_mps);
      return;
    case LiftPhase::enter:
      if (travelled < config_.lift_depth_m) {
        command_ = hold(config_.lift_speed_mps);
        return;
      }
      {
        const nav::HandOver& h = follower_->route().handovers.at(follower_->leg());
        const int floors =
            std::abs(building_.module(h.to_module).floor - building_.module(h.from_module).floor);
        lift_ride_until_ =
            now_ + std::chrono::duration_cast<core::Duration>(core::seconds(
                       config_.lift_ride_s_per_floor * floors + config_.lift_extra_wait_s));
      }
      lift_phase_ = LiftPhase::ride;
      say(Cue::lift_ride, "riding the lift");
      std::snprintf(text_, sizeof text_, "ride %s", lift_portal_.c_str());
      event("lift", text_);
      return;
    case LiftPhase::ride:
      if (now_ < lift_ride_until_) return;
      lift_reseed();
      lift_phase_ = LiftPhase::leave;
      lift_start_odom_ = odom_now_;
      say(Cue::lift_leave, "leaving the lift");
      std::snprintf(text_, sizeof text_, "leave %s in module %d", lift_portal_.c_str(), module());
      event("lift", text_);
      command_ = hold(-config_.lift_speed_mps);
      return;
    case LiftPhase::leave:
      if (travelled < config_.lift_depth_m) {
        command_ = hold(-config_.lift_speed_mps);
        return;
      }
      scan_updates_ = true;
      follower_->lift_arrived();
      mode_ = Mode::driving;
      std::snprintf(text_, sizeof text_, "arrived %s in module %d", lift_portal_.c_str(), module());
      event("lift", text_);
      on_leg_change();
      return;
  }
}

void Mission::lift_reseed() {
  const nav::HandOver& h = follower_->route().handovers.at(follower_->leg());
  // The robot is at the same place relative to the destination's end of the portal: the
  // rigid motion taking the from-end's segment onto the to-end's (the identity for lift ends
  // drawn at the same coordinates, as the campus has them).
  core::Pose2 car = pose_now_;
  const manifest::PortalEnd* a = portal_end(building_, h.portal_id, h.from_module);
  const manifest::PortalEnd* b = portal_end(building_, h.portal_id, h.to_module);
  if (a && b) {
    const core::Vec2 ma = 0.5 * (a->a + a->b), mb = 0.5 * (b->a + b->b);
    const double phi =
        std::atan2((b->b - b->a).y, (b->b - b->a).x) - std::atan2((a->b - a->a).y, (a->b - a->a).x);
    const core::Pose2 from_a = core::Pose2{ma.x, ma.y, 0}.between(pose_now_);
    car = core::Pose2{mb.x, mb.y, phi}.compose(from_a);
  }
  ModuleMap& m = tables_.switch_to(h.to_module);
  const double sxy = config_.lift_seed_sigma_xy_m, st = config_.lift_seed_sigma_theta_rad;
  m.localizer.filter().init_gaussian(car,
                                     Eigen::Vector3d(sxy * sxy, sxy * sxy, st * st).asDiagonal());
  seed_fresh();
  scan_updates_ = false;  // still in the car: odometry only until it has left
  est_pose_ = pose_now_ = car;
}

// ----- outputs -----

void Mission::record(bool scan) {
  logs::LogWriter* w = parts_.record;
  if (!w) return;
  if (scan && tables_.has_current()) {
    const mcl::ScanView v = tables_.current().localizer.view_of(scan_);
    scan_record_.stamp = scan_.stamp;
    scan_record_.angle_min_rad = v.angle_min_rad;
    scan_record_.angle_increment_rad = v.angle_increment_rad;
    scan_record_.ranges.assign(v.ranges.begin(), v.ranges.end());
    w->write(scan_record_);
  }
  if (base_ok_) {
    const core::TimePoint t = base_.stamp == core::TimePoint{} ? now_ : base_.stamp;
    double v = 0, om = 0;
    if (last_record_t_ != core::TimePoint{} && t > last_record_t_) {
      const double dt = core::to_seconds(t - last_record_t_);
      const core::Pose2 d = last_record_odom_.between(odom_now_);
      v = d.x / dt;
      om = d.theta / dt;
    }
    if (t > last_record_t_ || last_record_t_ == core::TimePoint{}) {
      w->write(logs::OdometryRecord{t, odom_now_, v, om});
      last_record_t_ = t;
      last_record_odom_ = odom_now_;
    }
  }
  w->write(logs::CommandRecord{now_, command_.v_mps, command_.omega_radps});
}

void Mission::publish_status() {
  Status& s = status_;
  s.t_s = now_s();
  s.state = state();
  s.message = last_message_;
  s.module = module();
  s.floor = 0;
  for (const auto& m : building_.modules)
    if (m.id == s.module) s.floor = m.floor;
  s.localized = localized();
  s.pose = pose_now_;
  s.covariance = covariance_;
  s.lost = lost_;
  s.particles.clear();
  s.scan.clear();
  s.path.clear();
  if (tables_.has_current() && have_pose_) {
    const mcl::ParticleFilter& f = tables_.current().localizer.filter();
    const int n = f.size();
    const int stride = std::max(1, (n + config_.status_particles - 1) / config_.status_particles);
    for (int i = 0; i < n; i += stride) s.particles.push_back(f.particle(i));
    if (have_scan_) {
      const core::Pose2 lidar = pose_now_.compose(config_.follower.lidar_mount);
      const std::size_t step = std::max<std::size_t>(1, scan_.size() / 720);
      for (std::size_t i = 0; i < scan_.size(); i += step) {
        const double r = scan_.range_m[i];
        if (!(r > 0)) continue;
        const double b = scan_.bearing_rad[i];
        s.scan.push_back(lidar.transform({r * std::cos(b), r * std::sin(b)}));
      }
    }
  }
  s.has_goal = goal_.has_value();
  if (goal_) {
    s.goal_module = goal_->module;
    s.goal = goal_->p;
  }
  s.progress = follower_ ? follower_->progress() : 0.0;
  if (follower_ && follower_->module() == s.module) {
    const auto& pts = follower_->route().legs[follower_->leg()].points;
    s.path.insert(s.path.end(), pts.begin(), pts.end());
  }
  s.battery = base_.battery;
  s.cycle = times_;
  parts_.board.publish(s);
}

bool Mission::localized() const {
  return have_pose_ && mode_ != Mode::localizing && mode_ != Mode::lost;
}

void Mission::save_state() {
  if (parts_.state_file.empty() || !localized() || !scan_updates_) return;
  write_state_file(parts_.state_file, robot_state());
  ++stats_.state_writes;
}

void Mission::shutdown() {
  command_ = io::DriveCommand::stop();
  parts_.drive.drive(command_);
  save_state();
  parts_.board.close();
}

void Mission::run(const std::atomic<bool>& stop, bool exit_on_arrival) {
  core::TimePoint next = parts_.clock.now();
  while (!stop.load()) {
    step();
    if (exit_on_arrival && mode_ == Mode::arrived) return;
    next += config_.period;
    const core::TimePoint now = parts_.clock.now();
    if (next < now) next = now;  // a late cycle: start the next one at once, don't catch up
    io::sleep_until(parts_.clock, next);
  }
}

}  // namespace floorcast::robot

#include "floorcast/replay/replay.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <ctime>

#include "floorcast/core/error.hpp"
#include "floorcast/core/limits.hpp"
#include "floorcast/replay/log_sources.hpp"
#include "floorcast/robot/loop.hpp"
#include "floorcast/robot/mcl_localizer.hpp"

namespace floorcast::replay {

mcl::MotionConfig default_odometry_noise() {
  mcl::MotionConfig m;
  m.alpha1 = 0.02;
  m.alpha2 = 0.002;
  m.alpha3 = 0.01;
  m.alpha4 = 0.001;
  m.uncertain_short_direction = false;
  return m;
}

std::vector<logs::TrackRow> reference_track(const logs::Log& log) {
  std::vector<logs::TrackRow> out;
  for (const auto& s : log.scans)
    if (s.reference) out.push_back({s.stamp, *s.reference});
  return out;
}

std::string describe_convergence(const ReplayResult& r) {
  if (!r.convergence)
    return core::str_cat("floorcast replay: global localization did not converge in ",
                         r.track.size(), " scans\n");
  const Convergence& c = *r.convergence;
  char buf[320];
  int n = std::snprintf(
      buf, sizeof buf,
      "floorcast replay: converged at scan %zu (row %zu, t = %.3f s, %.3f s after "
      "the start) at %.3f, %.3f, %.1f deg (best cluster %.0f %% of the weight)",
      c.scan, c.row, core::to_seconds(c.stamp), core::to_seconds(c.after), c.pose.x, c.pose.y,
      c.pose.theta * 180.0 / 3.14159265358979323846, 100.0 * c.best_cluster_weight);
  if (c.reference)
    n += std::snprintf(buf + n, sizeof buf - std::size_t(n),
                       "; %.3f m and %.1f deg from the reference",
                       std::hypot(c.pose.x - c.reference->x, c.pose.y - c.reference->y),
                       std::abs(core::angle_diff(c.pose.theta, c.reference->theta)) * 180.0 /
                           3.14159265358979323846);
  return std::string(buf, std::size_t(n)) + "\n";
}

namespace {

// The replay's estimate sink: the track (one row per scan) and the filter's health, kept in
// memory for the caller (and its evaluation), with room for every row reserved up front.
class TrackRecorder final : public robot::EstimateSink {
 public:
  TrackRecorder(std::size_t rows, ReplayResult& out) : out_(out) {
    out_.track.reserve(rows);
    out_.lost.reserve(rows);
  }
  void publish(const robot::Estimate& e) override {
    const Eigen::Matrix3d& c = e.covariance;
    out_.track.push_back(
        {e.stamp, e.pose, logs::TrackHealth{c(0, 0), c(0, 1), c(1, 1), c(2, 2), e.lost}});
    out_.lost.push_back(e.lost);
  }

 private:
  ReplayResult& out_;
};

// The pose a tracking replay starts from must lie on the table's free space: a start of
// (1e6, -1e6) on a 4 x 3 m map ran a whole track 1000 km away.
void check_start(const core::Pose2& start, const artifacts::RayTableView& table,
                 std::string_view from) {
  const core::GridGeometry& g = table.geometry();
  const core::Vec2 o = g.origin_m();
  const std::string pose = core::str_cat("the start pose (", start.x, ", ", start.y, ", ",
                                         start.theta, ") (", from, ")");
  const std::ptrdiff_t cell = table.cell_of(start.x, start.y);
  if (cell < 0)
    core::fail("replay: ", pose, " is outside the map: the ray table covers x ", o.x, " .. ",
               o.x + g.width_m(), " m, y ", o.y, " .. ", o.y + g.height_m(),
               " m (use --global when the start is unknown)");
  if (!table.was_cast(std::size_t(cell))) {
    const core::CellIndex c = g.cell_at(std::size_t(cell));
    core::fail("replay: ", pose, " lies in cell (row ", c.row, ", col ", c.col,
               ") that the table did not cast (an occupied or unknown cell, not free space; "
               "use --global when the start is unknown)");
  }
}

}  // namespace

void ReplayOptions::validate() const {
  // Standard deviations of the start: lengths on the floor (0: exact) and up to pi rad, the
  // bounds parse_pose_sigma applies to the option (docs/conventions.md).
  core::limits::kFloorLength.check(initial_sigma.x(), "replay: --initial-sigma x");
  core::limits::kFloorLength.check(initial_sigma.y(), "replay: --initial-sigma y");
  core::limits::kHeadingSigma.check(initial_sigma.z(), "replay: --initial-sigma theta");
  // Where the start lies is checked against the table's map (replay_log): its extent says more
  // than the 100 km of limits::kCoordinate.
  if (initial &&
      !(std::isfinite(initial->x) && std::isfinite(initial->y) && std::isfinite(initial->theta)))
    core::fail("replay: --initial ", initial->x, ",", initial->y, ",", initial->theta,
               ": expected finite numbers");
  odometry_noise.validate("replay: --odometry-noise");
}

ReplayResult replay_log(const logs::Log& log, const artifacts::RayTableView& table,
                        const ReplayOptions& o) {
  o.validate();
  if (log.scans.empty()) core::fail("replay: the log has no scans");
  if (o.first_scan >= log.scans.size())
    core::fail("replay: first scan ", o.first_scan, " is beyond the log's ", log.scans.size(),
               " scans");
  const std::size_t end =
      o.max_scans ? std::min(log.scans.size(), o.first_scan + o.max_scans) : log.scans.size();
  for (const std::size_t s : o.snapshot_scans)
    if (s < o.first_scan || s >= end)
      core::fail("replay: snapshot scan ", s, " is outside the replayed scans ", o.first_scan,
                 " .. ", end - 1);
  ReplayResult res;
  res.config = o.config.for_table(table.max_range_m());
  res.mount = derive_mount(log);
  {
    mcl::SensorConfig& sc = res.config.sensor;
    const bool unset = sc.mount_x_m == 0 && sc.mount_y_m == 0 && sc.mount_yaw_rad == 0;
    if (o.mount_from_log && unset && res.mount.rigid) {
      sc.mount_x_m = res.mount.offset.x;
      sc.mount_y_m = res.mount.offset.y;
      sc.mount_yaw_rad = res.mount.offset.theta;
      res.mount_derived = true;
    }
    if (std::string w = mount_contradiction(res.mount, sc); !w.empty())
      res.warnings.push_back("warning: " + w);
  }
  const core::Pose2 mount{res.config.sensor.mount_x_m, res.config.sensor.mount_y_m,
                          res.config.sensor.mount_yaw_rad};
  robot::MclLocalizer localizer(res.config, table);
  const auto& first = log.scans[o.first_scan];
  if (o.global) {
    localizer.filter().init_global();
  } else {
    std::optional<core::Pose2> start = o.initial;
    // The reference is the laser's pose; the filter's is the robot's.
    if (!start && first.reference) start = first.reference->compose(mount.inverse());
    if (!start)
      core::fail(
          "replay: no --initial pose and the first scan has no reference pose (use --global)");
    check_start(*start, table,
                o.initial ? std::string("--initial")
                          : core::str_cat("the reference pose of scan ", o.first_scan));
    const Eigen::Vector3d var = o.initial_sigma.cwiseProduct(o.initial_sigma);
    localizer.filter().init_gaussian(*start, var.asDiagonal());
  }

  // The robot loop over the log: the same cycle the robot runs, without a base to drive.
  LogScanSource scans(log, o.first_scan, end);
  const LogClock clock(scans);
  LogOdometry log_odometry(log, scans);
  ReferenceOdometry reference_odometry(scans, o.odometry_noise, o.odometry_seed);
  io::BaseSource& base = o.odometry == OdometrySource::Reference
                             ? static_cast<io::BaseSource&>(reference_odometry)
                             : log_odometry;
  TrackRecorder track(end - o.first_scan, res);
  std::size_t max_beams = 0;
  for (std::size_t i = o.first_scan; i < end; ++i)
    max_beams = std::max(max_beams, log.scans[i].ranges.size());
  robot::LoopConfig lc;
  lc.max_beams = max_beams;
  robot::Loop loop({clock, scans, base, localizer, track, nullptr}, lc);
  const mcl::ParticleFilter& filter = localizer.filter();
  bool was_global = filter.global_mode();
  std::size_t rows_seen = 0;
  // A log-backed source has no scan only once the log has ended.
  // CPU time of this thread over the whole loop: the figure to read on a loaded machine,
  // where the wall time of an update also holds the waits for other processes and for the
  // table's pages coming from disk (a 1.4 GB table read cold made 22 ms "per update").
  const auto thread_cpu_s = [] {
    timespec ts{};
    clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
    return double(ts.tv_sec) + 1e-9 * double(ts.tv_nsec);
  };
  const double cpu0 = thread_cpu_s();
  while (loop.step() != robot::Cycle::NoScan) {
    if (res.track.size() == rows_seen) continue;  // no estimate this cycle (no odometry)
    rows_seen = res.track.size();
    const std::size_t row = rows_seen - 1, scan = scans.current_index();
    if (was_global && !filter.global_mode() && !res.convergence) {
      const logs::TrackRow& r = res.track[row];
      res.convergence = Convergence{scan,
                                    row,
                                    r.stamp,
                                    r.stamp - res.track.front().stamp,
                                    r.pose,
                                    filter.estimate().best_cluster_weight,
                                    log.scans[scan].reference};
    }
    was_global = filter.global_mode();
    if (std::find(o.snapshot_scans.begin(), o.snapshot_scans.end(), scan) !=
        o.snapshot_scans.end()) {
      CloudSnapshot snap{scan, {}, {}};
      snap.poses.reserve(std::size_t(filter.size()));
      for (int i = 0; i < filter.size(); ++i) snap.poses.push_back(filter.particle(i));
      snap.weights.assign(filter.weights().begin(), filter.weights().end());
      res.snapshots.push_back(std::move(snap));
    }
  }
  const double cpu_s = thread_cpu_s() - cpu0;
  res.updates = loop.stats().updates;
  res.counts = localizer.filter().counts();
  res.mean_update_us =
      res.updates ? std::chrono::duration<double, std::micro>(loop.stats().update_time).count() /
                        double(res.updates)
                  : 0.0;
  res.mean_cpu_us = res.updates ? 1e6 * cpu_s / double(res.updates) : 0.0;
  res.agreement = scan_agreement(log, o.first_scan, res.track, table, res.config.sensor);
  if (std::string w = agreement_warning(res.agreement); !w.empty()) res.warnings.push_back(w);
  return res;
}

mcl::CalibrationResult calibrate_sensor(const logs::Log& log, const artifacts::RayTableView& table,
                                        const mcl::SensorConfig& configured, std::size_t stride) {
  if (stride < 1) core::fail("calibrate-sensor: stride must be >= 1");
  mcl::MclConfig whole;  // the sensor's max range resolved against the table (0: the table's)
  whole.sensor = configured;
  const mcl::SensorConfig initial = whole.for_table(table.max_range_m()).sensor;
  std::vector<double> z, zs;
  const core::Pose2 mount{initial.mount_x_m, initial.mount_y_m, initial.mount_yaw_rad};
  std::size_t used = 0;
  for (std::size_t i = 0; i < log.scans.size(); i += stride) {
    const auto& s = log.scans[i];
    if (!s.reference) continue;
    const core::Pose2 laser = s.reference->compose(mount);
    const std::ptrdiff_t cell = table.cell_of(laser.position());
    if (cell < 0 || !table.was_cast(std::size_t(cell))) continue;
    const auto lin = std::size_t(cell);
    ++used;
    for (std::size_t k = 0; k < s.ranges.size(); ++k) {
      const double r = double(s.ranges[k]);
      const bool no_return = !(r > 0) || r >= initial.max_range_m;
      if (no_return && !initial.use_max_readings) continue;
      if (!no_return && r < initial.min_range_m) continue;
      const int bin =
          table.nearest_bin(laser.theta + s.angle_min_rad + double(k) * s.angle_increment_rad);
      z.push_back(no_return ? initial.max_range_m : r);
      zs.push_back(std::min(table.range_m(lin, bin), initial.max_range_m));
    }
  }
  if (used == 0)
    core::fail("calibrate-sensor: no scan with a reference pose in the table's free space");
  return mcl::learn_intrinsic_parameters(z, zs, initial);
}

}  // namespace floorcast::replay

#include "floorcast/replay/replay.hpp"

#include <chrono>
#include <cmath>

#include "floorcast/core/error.hpp"
#include "floorcast/mcl/motion_model.hpp"
#include "floorcast/mcl/particle_filter.hpp"

namespace floorcast::replay {

std::vector<logs::TrackRow> reference_track(const logs::Log& log) {
  std::vector<logs::TrackRow> out;
  for (const auto& s : log.scans)
    if (s.reference) out.push_back({s.t, *s.reference});
  return out;
}

ReplayResult replay_log(const logs::Log& log, const RayTableView& table, const ReplayOptions& o) {
  if (log.scans.empty()) fail("replay: the log has no scans");
  if (o.first_scan >= log.scans.size())
    fail("replay: first scan ", o.first_scan, " is beyond the log's ", log.scans.size(), " scans");
  const std::size_t end =
      o.max_scans ? std::min(log.scans.size(), o.first_scan + o.max_scans) : log.scans.size();
  mcl::ParticleFilter filter(o.config, table);
  const auto& first = log.scans[o.first_scan];
  if (o.global) {
    filter.init_global();
  } else {
    std::optional<Pose2> start = o.initial;
    if (!start) start = first.reference;
    if (!start)
      fail("replay: no --initial pose and the first scan has no reference pose (use --global)");
    const Eigen::Vector3d var = o.initial_sigma.cwiseProduct(o.initial_sigma);
    filter.init_gaussian(*start, var.asDiagonal());
  }
  // Odometry synthesised from the reference: pose increments through the motion model's noise.
  const mcl::MotionModel noise(o.odometry_noise);
  mcl::Rng noise_rng(o.odometry_seed);
  Pose2 synthetic{0, 0, 0};
  std::optional<Pose2> previous_reference;
  ReplayResult res;
  double total_us = 0;
  for (std::size_t i = o.first_scan; i < end; ++i) {
    const logs::ScanRecord& s = log.scans[i];
    Pose2 odom;
    if (o.odometry == OdometrySource::Reference) {
      if (!s.reference) fail("replay: scan ", i, " has no reference pose to rebuild odometry from");
      if (previous_reference) {
        // The reference increment applied to the synthetic odometry frame, then perturbed.
        const Pose2 ideal_step = previous_reference->between(*s.reference);
        const Pose2 ideal = synthetic.compose(ideal_step);
        const auto u2 = mcl::OdometryDelta::between(synthetic, ideal,
                                                    o.odometry_noise.min_translation_for_heading_m);
        synthetic = noise.sample(synthetic, u2, noise.noise_for(u2), noise_rng);
      }
      previous_reference = s.reference;
      odom = synthetic;
    } else if (s.odometry) {
      odom = *s.odometry;
    } else {
      odom = logs::odometry_at(log.odometry, s.t);
    }
    const mcl::ScanView scan{s.angle_min_rad, s.angle_increment_rad, s.ranges};
    const auto t0 = std::chrono::steady_clock::now();
    const bool updated = filter.update(odom, scan);
    const auto t1 = std::chrono::steady_clock::now();
    if (updated) {
      ++res.updates;
      total_us += std::chrono::duration<double, std::micro>(t1 - t0).count();
    }
    res.track.push_back({s.t, filter.estimate().pose});
    res.lost.push_back(filter.estimate().lost);
  }
  res.mean_update_us = res.updates ? total_us / double(res.updates) : 0.0;
  return res;
}

mcl::CalibrationResult calibrate_sensor(const logs::Log& log, const RayTableView& table,
                                        const mcl::SensorConfig& initial, std::size_t stride) {
  if (stride < 1) fail("calibrate-sensor: stride must be >= 1");
  std::vector<double> z, zs;
  const Pose2 mount{initial.mount_x_m, initial.mount_y_m, initial.mount_yaw_rad};
  std::size_t used = 0;
  for (std::size_t i = 0; i < log.scans.size(); i += stride) {
    const auto& s = log.scans[i];
    if (!s.reference) continue;
    const Pose2 laser = s.reference->compose(mount);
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
  if (used == 0) fail("calibrate-sensor: no scan with a reference pose in the table's free space");
  return mcl::learn_intrinsic_parameters(z, zs, initial);
}

}  // namespace floorcast::replay

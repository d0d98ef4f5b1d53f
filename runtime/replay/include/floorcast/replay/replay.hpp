#pragma once
// Replaying a log through the robot loop (`floorcast replay`), and learning the sensor model
// from scans at known poses (`floorcast calibrate-sensor`). Library functions, so that tests
// run exactly what the command runs.
#include <Eigen/Core>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "floorcast/artifacts/ray_table.hpp"
#include "floorcast/logs/log.hpp"
#include "floorcast/logs/track.hpp"
#include "floorcast/mcl/beam_model.hpp"
#include "floorcast/mcl/config.hpp"
#include "floorcast/mcl/particle_filter.hpp"
#include "floorcast/replay/from_data.hpp"

namespace floorcast::replay {

enum class OdometrySource {
  Log,        // the log's odometry (CARMEN: the scan's odom pose; floorcast: ODOM interpolated)
  Reference,  // increments of the reference poses, perturbed by the motion model's noise
};

// The noise of the synthetic odometry (OdometrySource::Reference, floorcast noisy-log): Table
// 5.6 as printed with alpha 0.02, 0.002, 0.01, 0.001 (replay --odometry-noise's default), not
// the filter's defaults, so that the synthetic odometry does not change when the filter's
// defaults do.
mcl::MotionConfig default_odometry_noise();

struct ReplayOptions {
  mcl::MclConfig config;
  bool global = false;                 // uniform over free cells, else initial (or the first
  std::optional<core::Pose2> initial;  // scan's reference pose when initial is unset)
  Eigen::Vector3d initial_sigma{0.1, 0.1, 0.05};  // m, m, rad
  OdometrySource odometry = OdometrySource::Log;
  // For OdometrySource::Reference (alphas, noise kind).
  mcl::MotionConfig odometry_noise = default_odometry_noise();
  std::uint64_t odometry_seed = 7;
  std::size_t first_scan = 0;  // replay scans [first_scan, first_scan + max_scans)
  std::size_t max_scans = 0;   // 0: to the end
  // Scans (indices into the log) after whose update the particle cloud is kept in
  // ReplayResult::snapshots (replay --png --snapshots); indices outside the replayed range are
  // refused by replay_log.
  std::vector<std::size_t> snapshot_scans;
  // Take the LIDAR mount from the log when it carries one rigid laser-to-robot offset and the
  // configuration leaves the mount at 0 (the default): derive_mount.
  bool mount_from_log = true;
  // Throws naming the option (as `floorcast replay` spells it) and its valid range: sigmas
  // 0 or 0.1 mm..1 km and 0..pi rad, |initial| <= 100 km, the odometry noise as motion.*.
  void validate() const;
};

// When and where a global localization converged: the first scan after which the filter left
// its global mode (its best cluster held the configured share of the weight, config
// estimate.converged_*).
struct Convergence {
  std::size_t scan = 0;    // index into the log
  std::size_t row = 0;     // index into the track
  core::TimePoint stamp;   // the scan's
  core::Duration after{};  // since the first replayed scan
  core::Pose2 pose;        // the estimate then
  double best_cluster_weight = 0.0;
  std::optional<core::Pose2> reference;  // the scan's reference pose, when the log has one
};

// The particle cloud after the update of one scan.
struct CloudSnapshot {
  std::size_t scan = 0;  // index into the log
  std::vector<core::Pose2> poses;
  std::vector<double> weights;  // normalised
};

struct ReplayResult {
  std::vector<logs::TrackRow> track;       // one row per scan, with its covariance and health
  std::vector<double> lost;                // the filter's health per row
  std::optional<Convergence> convergence;  // global runs that converged
  std::vector<CloudSnapshot> snapshots;    // options.snapshot_scans, in the order replayed
  std::size_t updates = 0;                 // scans that passed the gate
  mcl::UpdateCounts counts;                // the filter's: updated, gated, no usable beam, reset
  double mean_update_us = 0.0;             // wall time of the updates that ran
  double mean_cpu_us = 0.0;           // the loop's thread CPU time (every scan) per update that ran
  mcl::MclConfig config;              // as the filter ran it (max range, mount resolved)
  MountFromLog mount;                 // what the log says about the mount
  bool mount_derived = false;         // config's mount came from the log
  Agreement agreement;                // the first scans against the table at the estimates
  std::vector<std::string> warnings;  // one line each: contradicting mount, foreign log
};

// The robot loop (robot::Loop) over the log's scans [first_scan, first_scan + max_scans) as
// log-backed sources (log_sources.hpp), localizing with robot::MclLocalizer, the track
// collected by the estimate sink; no base is driven. Validates `options`; a tracking start (the
// initial pose, or the first scan's reference) outside the table's grid or in a cell it did
// not cast is refused, naming the pose and the map's extent.
ReplayResult replay_log(const logs::Log& log, const artifacts::RayTableView& table,
                        const ReplayOptions& options);

// For `replay --global`: "converged at scan S (t = T s, D s after the start) at x, y, theta
// [, E m and F deg from the reference]" or "did not converge (N scans)", one line.
std::string describe_convergence(const ReplayResult& result);

// The reference poses of the log's scans as a track.
std::vector<logs::TrackRow> reference_track(const logs::Log& log);

// learn_intrinsic_parameters over every reading of every `stride`-th scan with a reference
// pose; z* from the table at the LIDAR's cell and nearest bin (mounting offset applied), by
// the view's cell_of / nearest_bin, the arithmetic the filter's beam model uses.
mcl::CalibrationResult calibrate_sensor(const logs::Log& log, const artifacts::RayTableView& table,
                                        const mcl::SensorConfig& initial, std::size_t stride = 1);

}  // namespace floorcast::replay

#pragma once
// Every parameter of Monte Carlo Localization in one typed, validated configuration. Defaults
// are documented per field in docs/mcl.md (the appendices' choices where they made one: 500
// particles, 36 beams). A YAML file and `--set section.key=value` flags fill it; unknown keys
// and out-of-range values are errors naming the key.
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include "floorcast/core/pose.hpp"

namespace floorcast::mcl {

enum class MotionNoise { Gaussian, Triangular };
enum class SensorModelKind { Beam, LikelihoodField };
enum class ResamplerKind { Systematic, Multinomial };

struct MotionConfig {
  // sample_motion_model_odometry (Thrun et al. 2005, p. 136). The argument of sample() is a
  // variance: rotation variance = alpha1 rot^2 + alpha2 trans^2, translation variance =
  // alpha3 trans^2 + alpha4 (rot1^2 + rot2^2).
  // Defaults tuned on the Intel log and checked on CSAIL and on noisy odometry
  // (docs/parameters.md "Built-in defaults"; alpha2..4 were 0.005, 0.05, 0.005).
  double alpha1 = 0.05;   // rad^2/rad^2: rotation noise from rotation
  double alpha2 = 0.002;  // rad^2/m^2: rotation noise from translation
  double alpha3 = 0.02;   // m^2/m^2: translation noise from translation
  double alpha4 = 0.002;  // m^2/rad^2: translation noise from rotation
  MotionNoise noise = MotionNoise::Gaussian;
  // Below this translation delta_rot1 is taken as 0: the direction of a millimetre of
  // odometry is noise, and turning in place must not become a 180-degree spin.
  double min_translation_for_heading_m = 0.01;
  // The textbook sampler scales the rotation noise with the rot1 of the *measured* increment.
  // When the translation is shorter than its own noise (alpha3 trans^2 + alpha4 (2 (pi/2)^2)),
  // its direction, and so the split into rot1 and rot2, is noise: the true increment may have had
  // |rot1| up to 90 degrees (the largest after the backward flip) with the rotation noise that
  // goes with it. With this switch both rotations are perturbed as if |rot1| and |rot2| were at
  // least 90 degrees in that case (docs/mcl.md, "Motion"). Off: Table 5.6 as printed. Off by
  // default: with the gate's 5 cm updates most of a slow robot's increments count as short
  // (below 10 cm with these alphas), and the widened 15-degree heading noise per update lost
  // the simulated robot in runtime/robot's door and lift missions.
  bool uncertain_short_direction = false;

  // The motion.* rules of MclConfig::validate() for a MotionConfig used on its own (replay's
  // --odometry-noise): throws naming `what` and the coefficient ("--odometry-noise alpha1").
  void validate(std::string_view what) const;
};

struct SensorConfig {
  // The most beams per scan (0.1 degree over a full turn): MclConfig::validate() refuses more,
  // and the beam model sizes its per-update array of likelihood columns with it.
  static constexpr int kMaxBeams = 3600;

  SensorModelKind model = SensorModelKind::Beam;
  int beams = 36;  // K bearings spread evenly over the scan (appendix V: 36 of 360)
  // Beam model mixture (Thrun et al. 2005, p. 153); the four weights sum to 1.
  double z_hit = 0.85;
  double z_short = 0.05;
  double z_max = 0.0;
  double z_rand = 0.10;
  double sigma_hit_m = 0.10;
  double lambda_short_per_m = 0.5;
  // z_max of the sensor: readings at or beyond it are no-returns. 0: the ray table's own max
  // range (its `max_range_m` attribute), so that a table cast to 20 m is read to 20 m without
  // a setting; a value above the table's is refused (the table cannot say what lies beyond).
  double max_range_m = 0.0;
  double min_range_m = 0.15;  // readings closer are invalid (RPLIDAR A1: 0.15 m)
  // When true, no-return readings become z = max_range and are scored by p_max; when false
  // (the appendices) they are dropped, and z_max must then be 0.
  bool use_max_readings = false;
  // LIDAR pose in the robot frame (metres, radians).
  double mount_x_m = 0.0;
  double mount_y_m = 0.0;
  double mount_yaw_rad = 0.0;
  // The scan's log-likelihood is multiplied by this before it weighs the particles (tempering,
  // p(z | x)^e). The beams are not independent as the model assumes, and with e = 1 the
  // posterior is so peaked that a uniform cloud collapses onto one lucky wrong particle at the
  // first update; Thrun et al. 2005, p. 155 recommend such dampening in practice.
  double likelihood_exponent = 0.2;
  // After init_global() the filter weighs with a smoother model until the best cluster has
  // converged (estimate.converged_*): no particle of a uniform cloud lies close enough to the
  // truth for the tracking model. The sigma applies to the beam model (the likelihood field
  // keeps sigma_hit_m and switches only the exponent).
  double global_sigma_hit_m = 0.2;
  double global_likelihood_exponent = 0.05;
  // Likelihood field (Thrun et al. 2005, p. 172): distances are clamped here.
  double field_max_distance_m = 2.0;
};

struct ParticlesConfig {
  int count = 500;  // fixed particle count (appendix V), also the initial count with KLD
  bool kld = true;  // KLD-sampling (Fox 2003) adapts the count between min and max
  int min_count = 500;
  int max_count = 10000;
  double kld_epsilon = 0.05;  // bound on the K-L divergence
  double kld_delta = 0.01;    // 1 - confidence of the bound
  double kld_bin_xy_m = 0.25;
  double kld_bin_theta_rad = 0.17453292519943295;  // 10 degrees
};

struct ResamplingConfig {
  ResamplerKind method = ResamplerKind::Systematic;
  double neff_fraction = 0.5;  // resample when N_eff < neff_fraction * N
  int interval = 1;            // consider resampling every n-th sensor update
};

struct RecoveryConfig {
  // Augmented MCL (Thrun et al. 2005, p. 258): 0 < alpha_slow << alpha_fast <= 1. The averages
  // always run (they give the published "lost" value); inject = false only stops the injection.
  double alpha_slow = 0.001;
  double alpha_fast = 0.1;
  // Off by default (as ROS amcl's recovery_alpha_slow = 0): on the shared logs w_fast / w_slow
  // sits at 0.3..0.6 while the pose is right, so injection replaced up to half the cloud every
  // update, raised KLD's count, and lost the Intel log with noisy odometry (171 cm). The robot
  // relocalizes by its own rule (runtime/robot Mission: lost scans -> global init); `lost`
  // is published from the averages either way.
  bool inject = false;
};

struct GatingConfig {
  // A scan updates the filter only after this much motion since the last update (the first
  // scan always does).
  double min_distance_m = 0.05;
  double min_angle_rad = 0.08726646259971647;  // 5 degrees
};

struct EstimateConfig {
  // Clusters are connected groups of occupied bins of this size (x, y, heading).
  double cluster_xy_m = 0.5;
  double cluster_theta_rad = 0.5235987755982988;  // 30 degrees
  // A global localization has converged (the filter switches to the tracking model) when the
  // best cluster holds this share of the weight with position standard deviations below this.
  double converged_weight = 0.9;
  double converged_sd_m = 0.2;
};

struct MclConfig {
  MotionConfig motion;
  SensorConfig sensor;
  ParticlesConfig particles;
  ResamplingConfig resampling;
  RecoveryConfig recovery;
  GatingConfig gating;
  EstimateConfig estimate;
  std::uint64_t seed = 1;

  // Throws floorcast::core::Error naming the first invalid key, its value and its valid range
  // (every numeric key has one, docs/parameters.md), or the rule between keys it breaks.
  void validate() const;
  // The configuration for a table whose ranges end at table_max_range_m: max_range_m = 0
  // becomes the table's; a larger one is refused with a message naming both.
  MclConfig for_table(double table_max_range_m) const;
  // The most particles the filter will ever hold (what it preallocates).
  int capacity() const { return particles.kld ? particles.max_count : particles.count; }
};

// One documented parameter: its YAML path (section.key), unit and meaning. The table drives
// loading, `--print-config` and the documentation check.
struct ConfigField {
  std::string path;
  std::string unit;
  std::string meaning;
};
const std::vector<ConfigField>& config_fields();

// Reads YAML text (a mapping of sections) over `base`; unknown keys are errors naming
// `source`, the key and its line. Does not validate (call validate()).
MclConfig parse_config_yaml(std::string_view yaml, std::string_view source,
                            const MclConfig& base = {});
MclConfig load_config_file(const std::string& path, const MclConfig& base = {});
// Applies "section.key=value" (value in the YAML file's unit; a length or angle key, *_m or
// *_deg, also takes a unit suffix: "sensor.sigma_hit_m=7cm", "gating.min_angle_deg=0.1rad").
void apply_config_override(MclConfig& config, std::string_view assignment);
// The effective values as YAML, each with a comment giving unit and meaning.
std::string config_to_yaml(const MclConfig& config);

}  // namespace floorcast::mcl

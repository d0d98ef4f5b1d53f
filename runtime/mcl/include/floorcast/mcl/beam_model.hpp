#pragma once
// beam_range_finder_model (Thrun, Burgard & Fox 2005, Table 6.1, p. 158; densities pp. 153-157)
// and learn_intrinsic_parameters (Table 6.2, p. 160).
//
// The mixture p(z | z*) = z_hit p_hit + z_short p_short + z_max p_max + z_rand p_rand with
//   p_hit   = eta N(z; z*, sigma_hit^2) on [0, z_max], eta = 1 / (Phi((z_max - z*)/sigma) -
//             Phi(-z*/sigma)) (the truncated Gaussian's normaliser, eq. 6.6),
//   p_short = lambda e^(-lambda z) / (1 - e^(-lambda z*)) on [0, z*] (eq. 6.7-6.9),
//   p_max   = 1 at z = z_max (a point mass: the reading is a no-return),
//   p_rand  = 1 / z_max on [0, z_max).
// Corrections to appendix II: readings are combined as a sum of logarithms (the appendix's
// product q = q * p underflows to 0 for a few dozen beams), and p_max is switchable instead of
// silently absent.
#include <cstdint>
#include <span>
#include <vector>

#include "floorcast/mcl/config.hpp"

namespace floorcast::mcl {

// The densities as written in the book: the slow reference the table is checked against.
double p_hit(double z, double z_star, const SensorConfig& c);
double p_short(double z, double z_star, const SensorConfig& c);
double p_max(double z, const SensorConfig& c);  // 1 iff z >= max_range
double p_rand(double z, const SensorConfig& c);
double beam_density(double z, double z_star, const SensorConfig& c);

// log p(z | z*) precomputed on a lattice: z* at the ray table's range resolution (coarsened by
// a power of two only when the table would exceed kMaxEntries), z at the same step. Stored
// column-major (one column per measured z), so one beam's lookups across all particles touch
// one contiguous column.
class BeamLikelihoodTable {
 public:
  static constexpr std::size_t kMaxEntries = std::size_t{1} << 23;  // 32 MiB of float

  // table_max_range_m, range_scale_m: of the ray table (z* = raw * range_scale_m).
  BeamLikelihoodTable(const SensorConfig& config, double table_max_range_m, double range_scale_m);

  int shift() const { return shift_; }       // z* row = raw >> shift
  double step_m() const { return step_m_; }  // range_scale_m * 2^shift
  int rows() const { return rows_; }         // z* values
  int cols() const { return cols_; }         // z values; the last one is z = max_range
  // The z* that row r stands for (the centre of the raw values it covers).
  double z_star_of_row(int r) const;
  double z_of_col(int c) const { return c * step_m_; }
  // Column for a valid reading (z < max_range): the nearest lattice z, never the max column.
  int col_of_reading(double z) const;
  int max_col() const { return cols_ - 1; }
  int row_of_raw(std::uint32_t raw) const {
    const std::uint32_t r = raw >> shift_;
    return r < std::uint32_t(rows_) ? int(r) : rows_ - 1;
  }
  float log_p(int row, int col) const { return log_p_[std::size_t(col) * rows_ + row]; }
  const float* column(int col) const { return log_p_.data() + std::size_t(col) * rows_; }
  float min_log_p() const { return min_log_p_; }

 private:
  int shift_ = 0;
  double step_m_ = 0;
  double range_scale_m_ = 0;
  int rows_ = 0;
  int cols_ = 0;
  std::vector<float> log_p_;
  float min_log_p_ = 0;
};

// A scan as the filter sees it: bearings angle_min + i * angle_increment in the LIDAR frame
// (radians, counter-clockwise), ranges in metres, 0 or non-finite = no return.
struct ScanView {
  double angle_min_rad = 0.0;
  double angle_increment_rad = 0.0;
  std::span<const float> ranges;
};

// The beams chosen from one scan: K target bearings spread evenly over the scan, each taking
// the nearest valid reading within half the spacing of the targets (appendix V: 36 of 360).
// Bearings are in the robot frame (the mounting yaw added).
struct SelectedBeams {
  explicit SelectedBeams(int capacity)
      : bearing_rad(std::size_t(capacity)), range_m(std::size_t(capacity)),
        is_max(std::size_t(capacity)) {}
  int count = 0;
  std::vector<double> bearing_rad;
  std::vector<double> range_m;  // max_range for a no-return used as a max reading
  std::vector<std::uint8_t> is_max;
};

// Fills `out` (no allocation: capacity >= config.beams).
void select_beams(const ScanView& scan, const SensorConfig& config, SelectedBeams& out);

// learn_intrinsic_parameters (Thrun et al. 2005, Table 6.2, p. 160): EM over readings z_i
// with their expected ranges z*_i (cast from known poses). Starts from `initial` and returns
// the learnt z_hit, z_short, z_max, z_rand, sigma_hit_m, lambda_short_per_m (other fields
// copied). A reading z >= max_range counts as a max reading.
struct CalibrationResult {
  SensorConfig sensor;
  int iterations = 0;
  double log_likelihood = 0.0;  // sum over readings under the learnt model
  std::size_t readings = 0;
};
CalibrationResult learn_intrinsic_parameters(std::span<const double> z, std::span<const double> z_star,
                                             const SensorConfig& initial, int max_iterations = 200,
                                             double tolerance = 1e-9);

}  // namespace floorcast::mcl

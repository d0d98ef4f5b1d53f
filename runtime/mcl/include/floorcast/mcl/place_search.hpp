#pragma once
// Global localization from one scan by exhaustive search: every pose of a lattice over the
// table's free cells (a stride in x and y, every table bin of heading) is scored against the
// scan, and the best distinct poses seed the particle cloud
// (ParticleFilter::init_global(scan, search)).
//
// Why: a uniform cloud of a few thousand particles over a campus module (800 m^2, 360 degrees)
// puts one particle per 0.1 m^2 and per few degrees, so the particle nearest the truth usually
// scores worse than one at a look-alike place, and the cloud converges there. In the campus's
// corridor of identical offices a kidnapped robot was relocalized at four wrong offices in turn.
// The lattice scores the truth within half a stride and half a bin, with every beam, so the
// place that explains the scan best is among the seeds (the search of Olson 2009, "Real-time
// correlative scan matching", on a ray table instead of a rasterised likelihood: the table
// gives each pose's expected ranges by lookup, the beam model's lattice their log-likelihood).
// MCL then chooses among the seeds as the robot turns.
//
// The score is the beam model's log-likelihood (Thrun et al. 2005, Table 6.1, p. 158) with the
// global localization's sigma_hit, summed over the selected beams, on a coarser lattice of
// expected ranges than the filter's (kStepM): one beam's column (2.4 KB at 12 m) stays in the
// L1 cache while all headings of a cell add from it, where the filter's millimetre table spreads
// each column over 48 KB. The filter weighs the seeded particles with its own table afterwards.
// Cost: one lattice pose = one sum over the beams; campus module 01 (991 x 401 cells, 88 %
// free) at a 0.2 m stride is 7.8 M poses (docs/performance.md#place-search).
#include <cstddef>
#include <cstdint>
#include <span>
#include <vector>

#include "floorcast/artifacts/ray_table_view.hpp"
#include "floorcast/core/pose.hpp"
#include "floorcast/mcl/beam_model.hpp"
#include "floorcast/mcl/config.hpp"

namespace floorcast::mcl {

struct PlaceSearchConfig {
  double stride_m = 0.2;      // lattice spacing in x and y (rounded to whole cells, >= 1)
  int hypotheses = 48;        // distinct best poses kept
  double separation_m = 0.5;  // two kept poses are this far apart ...
  double separation_rad = 0.3490658503988659;  // ... or differ this much in heading (20 deg)
  // Throws floorcast::core::Error naming the field and the valid range.
  void validate() const;
};

struct PlaceHypothesis {
  core::Pose2 pose;           // robot pose, map frame
  double log_likelihood = 0;  // the search's score: a sum over the beams
};

class PlaceSearch {
 public:
  static constexpr double kStepM = 0.02;  // the score's lattice of expected ranges

  explicit PlaceSearch(const PlaceSearchConfig& config);
  const PlaceSearchConfig& config() const { return config_; }

  // Scores the lattice for `beams` (robot-frame bearings, ranges; sensor: the filter's sensor
  // configuration, resolved against the table, whose global_sigma_hit_m is used) and returns up
  // to config.hypotheses poses, best first, pairwise separated. Storage grows on the first
  // call and is reused after (no allocation on later calls for the same or a smaller table).
  std::span<const PlaceHypothesis> run(const artifacts::RayTableView& table,
                                       const SelectedBeams& beams, const SensorConfig& sensor);
  // Lattice poses scored by the last run().
  std::size_t scored() const { return scored_; }
  // log p(z_j | z*) for beam j of the last run() at the expected range `z_star_m` (for the
  // tests' one-pose-at-a-time reference): the value the search sums, z* rounded to kStepM.
  double beam_log_likelihood(int j, double z_star_m) const;

 private:
  template <class T>
  void score_cells(const artifacts::RayTableView& table, int stride, int n_beams);

  PlaceSearchConfig config_;
  double mount_x_ = 0, mount_y_ = 0;  // the LIDAR in the robot frame (m)
  int rows_ = 0;                      // expected ranges 0, kStepM, ..., (rows_ - 1) kStepM
  std::vector<float> log_p_;          // beam j's row r at j * rows_ + r
  std::vector<int> offset_;           // beam j's bearing in table bins (nearest)
  std::vector<std::int32_t> row_;     // one cell's expected-range rows, twice round
  std::vector<float> score_;          // one cell's score per heading bin
  std::vector<PlaceHypothesis> best_per_cell_;  // candidates: the best two headings per cell
  std::vector<PlaceHypothesis> kept_;
  std::size_t scored_ = 0;
};

}  // namespace floorcast::mcl

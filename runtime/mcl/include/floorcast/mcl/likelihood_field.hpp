#pragma once
// likelihood_field_range_finder_model (Thrun, Burgard & Fox 2005, Table 6.3, p. 172): a beam's
// end point is scored by its distance d to the nearest obstacle,
//   p = z_hit * N(d; 0, sigma_hit^2) + z_rand / z_max,
// no-returns are skipped (as the book does), and end points off the map score as d = max
// distance. The obstacles are where the ray table's rays end (cells a ray from a free cell
// stops in), so the field sees the same walls as the beam model without needing grid.h5; the
// per-cell log-likelihood is precomputed once.
#include <cstdint>
#include <vector>

#include "floorcast/artifacts/ray_table_view.hpp"
#include "floorcast/mcl/config.hpp"

namespace floorcast::mcl {

// Exact Euclidean distance transform (Felzenszwalb & Huttenlocher 2012) of a row-major mask:
// for every cell, the distance in cells to the nearest cell with obstacle[i] != 0 (a large
// value where there is none).
std::vector<float> distance_transform(int rows, int cols,
                                      const std::vector<std::uint8_t>& obstacle);

// Cells of the table where its rays end: the obstacles the table was cast against, as seen
// from free space.
std::vector<std::uint8_t> obstacles_from_table(const artifacts::RayTableView& table);

class LikelihoodField {
 public:
  LikelihoodField(const SensorConfig& config, const artifacts::RayTableView& table);
  const core::GridGeometry& geometry() const { return geometry_; }
  float log_p(std::size_t cell) const { return log_p_[cell]; }
  float log_p_outside() const { return log_p_outside_; }
  double distance_m(std::size_t cell) const { return distance_m_[cell]; }

 private:
  core::GridGeometry geometry_;
  std::vector<float> log_p_;
  std::vector<float> distance_m_;
  float log_p_outside_ = 0;
};

}  // namespace floorcast::mcl

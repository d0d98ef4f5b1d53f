#pragma once
// `raycast-gen verify`: recompute sampled table entries with the slow, obviously-correct
// reference caster and report the error distribution (docs/raycast.md#verify).
#include <cstdint>
#include <string>
#include <vector>

#include "floorcast/artifacts/navmesh.hpp"
#include "floorcast/artifacts/occupancy_grid.hpp"
#include "floorcast/artifacts/ray_table.hpp"

namespace floorcast::raycast {

struct VerifyOptions {
  std::size_t samples = 100000;
  std::uint64_t seed = 1;
  // Rays whose exact range jumps when the origin moves this far sideways graze a corner: their
  // range is ill-conditioned (any float rounding flips it) and they are counted apart.
  double graze_m = 1e-6;
  double required_fraction = 0.999;
};

struct VerifyReport {
  std::size_t samples = 0;
  std::size_t grazing = 0;                     // excluded from the fraction
  std::size_t within = 0;                      // |stored - exact| <= allowed_m
  double allowed_m = 0;                        // half a quantum + 0.5 mm (1 mm for uint16 at 1 mm)
  double max_error_m = 0;                      // over non-grazing samples
  double p50 = 0, p90 = 0, p99 = 0, p999 = 0;  // |error| percentiles, metres
  std::size_t mask_mismatches = 0;             // cells whose cast flag disagrees with the rule
  std::size_t uncast_nonzero = 0;              // entries of cells not cast that are not 0
  double required_fraction = 0.999;

  double fraction_within() const {
    const std::size_t n = samples - grazing;
    return n == 0 ? 1.0 : double(within) / double(n);
  }
  bool passed() const {
    return fraction_within() >= required_fraction && mask_mismatches == 0 && uncast_nonzero == 0;
  }
  std::string text() const;
};

// Checks that `grid` is the table's source (grid_sha256, lattice) and throws
// core::StaleArtifactError otherwise; `polygons` are required when the table was cast from
// polygons.
VerifyReport verify_table(const artifacts::RayTable& table, const artifacts::OccupancyGrid& grid,
                          const std::vector<artifacts::PolygonWithHoles>& polygons,
                          const VerifyOptions& options);

}  // namespace floorcast::raycast

#pragma once
// A pure-2D exact table caster for grids: a per-angle sweep (docs/raycast.md#sweep). For one
// heading, rays are parallel; in the coordinate u = y - s x (s the slope, after mapping the
// heading into the first octant) every ray is a line u = const travelling towards +x. Sweeping
// the source columns from the far side, the structure "which wall run does a ray at lateral
// coordinate u hit first, starting from the current column" is a sorted list of u-intervals;
// each column strip's wall pieces are laid over it, and the table cells of the column are
// answered by a merge walk. Work per angle: O(unit boundary edges + columns x visible runs +
// cells), independent of ray length. Exact: every range is computed in double from the run the
// list names; u-intervals of runs that share a corner share that endpoint bit for bit, so no ray
// slips between them.
#include <cstdint>
#include <functional>
#include <vector>

#include "floorcast/artifacts/occupancy_grid.hpp"
#include "floorcast/casters/scene.hpp"

namespace floorcast::casters {

// Runs body(i) for every i in [0, n), in any order and on any threads: the sweep's blocks of
// angles are independent. raycast-gen passes a TBB loop; empty means a plain loop (so this
// library needs no threading library).
using ParallelFor = std::function<void(int n, const std::function<void(int)>& body)>;

// Casts the whole table: out[cell * dirs.size() + k] = encode(range) for cast cells (mask != 0),
// 0 otherwise; every entry is written (out need not be initialised). encode_scale: metres per
// stored unit; T is uint16_t or uint8_t. The result does not depend on `parallel`.
template <class T>
void sweep_table(const artifacts::OccupancyGrid& grid, const TableLattice& lattice, Border border,
                 const std::vector<core::Vec2>& dirs, double max_range_m,
                 const std::vector<std::uint8_t>& mask, double encode_scale, T* out,
                 const ParallelFor& parallel = {});

}  // namespace floorcast::casters

#pragma once
// Maps for raycast-gen's tests and benchmark, built in code (no fixtures to drift).
#include <cstdint>

#include "floorcast/artifacts/occupancy_grid.hpp"

namespace floorcast::casters::testmaps {

// An empty room: `wall` cells of Occupied around a free interior, rows x cols cells of res.
artifacts::OccupancyGrid room(int rows, int cols, double res, int wall = 1, core::Vec2 origin = {});

// A synthetic office floor plan, repeatable from its seed: a building footprint (with an
// Unknown notch outside it), 4-cell walls on a jittered room lattice with door gaps, corridors,
// desks and cabinets as occupied blocks, round pillars and a few diagonal walls (staircase
// boundaries, as a raster import draws them). About half of the cells end up free at 1000 x 1000.
artifacts::OccupancyGrid floor_plan(int rows, int cols, double res, std::uint64_t seed);

// Rescales a grid by an integer factor (each cell becomes f x f cells): the same geometry at a
// finer resolution, to test that coarser tables keep the walls where the source has them.
artifacts::OccupancyGrid refine(const artifacts::OccupancyGrid& g, int f);

}  // namespace floorcast::casters::testmaps

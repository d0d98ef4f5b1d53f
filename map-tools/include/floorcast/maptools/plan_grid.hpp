#pragma once
// CAD print -> occupancy grid: the appendix VI workflow of the reference notes ("Preparing maps
// for robotics": crop at the origin, close the polylines, fill obstacles with a paint bucket,
// save a monochrome bitmap) done by a program. Steps, in order:
//   1. decode (PNG/BMP/PGM; gray, palette, RGB, RGBA over white paper; 8/16 bit; 1-bit BMP);
//      with an ink selection only the selected inks of a coloured print count (ink.hpp),
//   2. threshold the darkness of anti-aliased strokes into ink,
//   3. remove specks (ink components smaller than speck_size_m),
//   4. crop to the ink's extent; its lower-left corner is origin_m in the map frame,
//   4a. optionally (open_doors) erase door symbols drawn in the wall colour: a quarter arc about
//      a hinge on a wall end and the leaf from the hinge to the arc's end (plan_grid/doors.cpp),
//   5. draw the optional boundary ring (everything outside it becomes obstacle),
//   6. close breaks up to gap_close_m: the flood below runs on ink dilated by half the gap,
//   7. flood free space from the seeds (or the largest enclosed region); a flood that reaches the
//      drawing's edge is a leak, reported with the narrowest opening it passes,
//      (optionally: close outer openings up to close_openings_m and flood again); with a
//      boundary, every other enclosed region that holds a disc of fill_radius_m is flooded too
//      (rooms behind closed door leaves), and the regions not joined to the largest reported,
//   8. grow the flood back by the dilation radius (minus ink) so rooms keep their true size,
//   9. resample: a cell is occupied if any non-free pixel overlaps it.
// Conventions: docs/map-preparation.md.
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "floorcast/artifacts/navmesh.hpp"
#include "floorcast/artifacts/occupancy_grid.hpp"
#include "floorcast/core/geometry.hpp"
#include "floorcast/maptools/ink.hpp"

namespace floorcast::maptools {

struct PlanGridOptions {
  double pixel_size_m = 0.01;     // metres per pixel of the print
  double resolution_m = 0.0;      // grid cell size; 0 = the pixel size
  double ink_threshold = 0.35;    // a pixel is ink when its darkness (1 - luminance) >= this
  double speck_size_m = 0.03;     // ink components whose bounding box is smaller are removed
  double gap_close_m = 0.05;      // breaks in polylines up to this length are closed
  bool crop = true;               // crop to the drawing's extent (else keep the whole image)
  core::Vec2 origin_m;            // map-frame position of the (cropped) drawing's lower-left corner
  std::vector<core::Vec2> seeds;  // free-space seeds, map frame; empty = largest enclosed region
  std::optional<artifacts::Ring>
      boundary;  // closes the outline; outside of it is obstacle (map frame)
  // Openings in the outer wall up to this width are closed automatically (0: never; a leak is
  // then reported). Interior doorways are never touched: only what the outside reaches is.
  double close_openings_m = 0.0;
  // With a boundary: enclosed regions that hold a disc of this radius (the robot's footprint,
  // e.g. 0.17) and cover a disc of twice it are free too, not only the seeded or largest one.
  // 0 (the default) = only those: a table or pillar drawn as an outline encloses such a region
  // as well, and topology alone cannot tell it from a room behind a closed door.
  double fill_radius_m = 0.0;
  // Door symbols in the wall colour (leaf + swing arc) are found and erased, so that rooms
  // connect through their doorways (step 4a). Off by default: it alters the drawing.
  bool open_doors = false;
  InkSelection ink;  // coloured prints: which inks are walls (default: any non-white colour)

  void validate() const;  // throws naming the option
  double effective_resolution_m() const { return resolution_m > 0 ? resolution_m : pixel_size_m; }
  std::string describe() const;  // canonical "key=value ..." text recorded in provenance
};

// The narrowest opening a leaking flood passes on its way from a seed to the drawing's edge:
// closing it (or giving a boundary) stops the leak.
struct Leak {
  core::Vec2 location_m;  // centre of the opening, map frame
  double width_m;         // approximate clear width between the ink on both sides
  core::Vec2 edge_m;      // where the flood reaches the drawing's edge
};

// An opening in the outer wall that close_openings_m closed.
struct ClosedOpening {
  core::Vec2 centre_m;
  double width_m;  // extent of the closure (about the opening's width)
};

// A free region not connected (through the print's free pixels) to the largest one: a room the
// robot cannot reach on this grid.
struct FreeRegion {
  core::Vec2 centre_m;  // centroid, map frame
  double area_m2;
};

struct PlanGridResult {
  artifacts::OccupancyGrid grid{core::GridGeometry(1, 1, 1.0)};
  std::optional<Leak> leak;         // when set, `grid` shows the leaking flood and must not be used
  std::vector<core::Vec2> seeds_m;  // the seeds used (the chosen one when none was given)
  std::vector<ClosedOpening> closed_openings;
  int image_width = 0, image_height = 0;                        // decoded print, pixels
  int crop_x = 0, crop_y = 0, crop_width = 0, crop_height = 0;  // kept window, image pixels
  long specks_removed = 0;
  std::vector<InkColour> inks_used;  // with an ink selection: the colours that counted as ink
  // No seed and no enclosed region: `grid` shows the clear space free and the ink occupied, for
  // picking a seed; candidates are the clear regions (largest first, at most 10). Not a result.
  bool no_region = false;
  std::vector<FreeRegion> candidates;
  int regions_added = 0;                 // enclosed regions flooded by fill_radius_m
  int doors_opened = 0;                  // door symbols erased by open_doors
  std::vector<FreeRegion> disconnected;  // by decreasing area
  double free_fraction() const;
};

// Runs steps 1-9 on an image file. Throws floorcast::core::Error naming the file (and pixel, or
// seed) for undecodable or oversized images, blank drawings, seeds outside the drawing or inside
// a wall, and a flood with no enclosed region.
PlanGridResult build_plan_grid(const std::filesystem::path& image, const PlanGridOptions& options);

// Resamples `grid` to cells of `resolution_m` covering the same extent: a coarse cell is
// occupied if any overlapped fine cell is, else unknown if any is, else free.
artifacts::OccupancyGrid resample_grid(const artifacts::OccupancyGrid& grid, double resolution_m);

// preview.png: free white, occupied dark grey, unknown mid grey, seeds green, a leak red (circle
// at the opening, line to where it reaches the edge), closed openings magenta, candidate regions
// orange with their areas. PNG bytes.
std::string render_grid_preview(const artifacts::OccupancyGrid& grid,
                                const std::vector<core::Vec2>& seeds,
                                const std::optional<Leak>& leak,
                                const std::vector<ClosedOpening>& closed = {},
                                const std::vector<FreeRegion>& candidates = {});

}  // namespace floorcast::maptools

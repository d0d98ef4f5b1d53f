#pragma once
// Internal: the steps of build_plan_grid (floorcast/maptools/plan_grid.hpp lists them), one file
// each, so each can be tested on its own. Masks are CV_8UC1 images of the (cropped) print, row 0
// at the top; the fill mask holds kWall / kFlood / kClosed / 0 (clear).
#include <cstdint>
#include <opencv2/core.hpp>
#include <optional>
#include <string>
#include <vector>

#include "floorcast/artifacts/occupancy_grid.hpp"
#include "floorcast/core/geometry.hpp"
#include "floorcast/maptools/plan_grid.hpp"
#include "floorcast/rosmap/image_decode.hpp"

namespace floorcast::maptools::plan_grid {

inline constexpr std::uint8_t kWall = 255;    // ink dilated by the gap radius
inline constexpr std::uint8_t kFlood = 128;   // reached from a seed
inline constexpr std::uint8_t kClosed = 200;  // an outer opening closed by close_openings_m

// Pixel <-> map frame for the (cropped) print of W x H pixels: continuous image coordinates
// (u right, v down, pixel (col, row) covers [col, col+1) x [row, row+1)) and map metres
// (x right, y up, the image's lower-left corner at `origin`). Rows flip here, once.
struct Frame {
  double p;
  int w, h;
  core::Vec2 origin;
  core::Vec2 to_map(double u, double v) const { return {origin.x + u * p, origin.y + (h - v) * p}; }
  cv::Point2d to_image(core::Vec2 m) const {
    return {(m.x - origin.x) / p, h - (m.y - origin.y) / p};
  }
  core::Vec2 pixel_centre(int col, int row) const { return to_map(col + 0.5, row + 0.5); }
  // A box touching the drawing's edge (a flood whose box does has reached the edge).
  bool touches_edge(const cv::Rect& box) const {
    return box.x == 0 || box.y == 0 || box.x + box.width == w || box.y + box.height == h;
  }
};

// 1. decode.cpp. The darkness image (0 = paper, 255 = black). For an 8-bit gray print the
// darkness is computed in place in the decoder's buffer, which `source` then keeps alive;
// otherwise `source` is empty (the decoded colour image is freed once converted).
struct Darkness {
  cv::Mat mat;
  rosmap::DecodedImage source;
};
// Gray, palette, RGB and RGBA are accepted, 8 or 16 bit; a transparent pixel is white paper
// (composited over white). The header is checked (rosmap::probe_image_header) before any pixel
// buffer is allocated. Errors name `name`.
Darkness decode_darkness(const std::string& bytes, const std::string& name);
Darkness read_darkness(const std::filesystem::path& path);

// 2. threshold.cpp. In place: darkness >= ink_threshold (a fraction of black) becomes 255.
void threshold_ink(cv::Mat& darkness, double ink_threshold);

// 3. specks.cpp. Removes ink components whose bounding box is smaller than speck_px on both
// sides; returns how many.
long remove_specks(cv::Mat& ink, int speck_px);

// 4. crop.cpp. The window of `ink` kept: the ink's bounding box (crop) or the whole image.
// Throws naming `name` when there is no ink to crop to.
cv::Rect drawing_window(const cv::Mat& ink, bool crop, const std::string& name,
                        double ink_threshold, long specks_removed);

// 4a. doors.cpp, open_doors: door symbols drawn in the wall colour (a leaf from the hinge on a
// wall end, a quarter arc about the hinge from the leaf's end to the far jamb), in print pixels
// of the (cropped) ink; open_doors erases their ink and returns how many.
struct DoorSymbol {
  cv::Point2d hinge, leaf_end, arc_end;
  double radius;  // px, the leaf's length
};
std::vector<DoorSymbol> find_doors(const cv::Mat& ink, const Frame& fr);
int open_doors(cv::Mat& ink, const Frame& fr);

// 5. boundary.cpp. Everything outside `ring` (map frame) becomes ink, and the ring itself.
void draw_boundary(cv::Mat& ink, const artifacts::Ring& ring, const Frame& fr);

// 6. gaps.cpp. The gap-closing radius in pixels, and the fill mask: ink dilated by a disc of that
// radius (kWall), clear elsewhere; the flood runs on it, so breaks up to 2r pixels are sealed.
int gap_radius_px(double gap_close_m, double pixel_size_m);
cv::Mat close_gaps(const cv::Mat& ink, int radius_px);
// The seeds in pixels: each must lie on the drawing and off the ink; one inside the dilation
// moves to the nearest clear pixel. Throws naming `name`, the seed and the print's pixel.
std::vector<cv::Point> place_seeds(const std::vector<core::Vec2>& seeds, const cv::Mat& ink,
                                   const cv::Mat& fill, const Frame& fr, int radius_px,
                                   const cv::Point& crop_offset, double gap_close_m,
                                   const std::string& name);

// 7. flood.cpp. One flood of the fill mask as flooded_regions needs it: its pixel count, the sums
// of its pixels' columns and rows (the centroid), and its first pixel in raster order (the order
// in which a connected-component labelling of the flooded pixels would number it).
struct FloodRecord {
  long long area = 0, sum_x = 0, sum_y = 0;
  cv::Point first{-1, -1};
};
using FloodLog = std::vector<FloodRecord>;
// Floods kFlood from each seed not yet flooded (4-connected) and returns the union of the
// flooded boxes; each flood is appended to `log` when one is given.
cv::Rect flood_from_seeds(cv::Mat& fill, const std::vector<cv::Point>& seeds,
                          FloodLog* log = nullptr);
// Without seeds: a pixel of the largest clear region that stays off the drawing's edge
// (4-connected, as the flood), or none.
std::optional<cv::Point> largest_enclosed_region(const cv::Mat& fill, const Frame& fr);

// 7c. flood.cpp. With a boundary: floods every clear region off the drawing's edge that holds a
// disc of radius_m and covers a disc of 2 radius_m (a room behind a closed door, not a pillar's
// interior); returns how many, each appended to `log` when one is given. Then the flooded
// regions (4-connected) other than the largest, by decreasing area: from the mask (a labelling
// of the whole print), or from the log of every flood that made the mask's kFlood pixels (the
// same regions, since each flood fills a whole clear component, without the labelling).
int flood_enclosed_regions(cv::Mat& fill, const Frame& fr, double radius_m,
                           FloodLog* log = nullptr);
std::vector<FreeRegion> flooded_regions(const cv::Mat& fill, const Frame& fr);
std::vector<FreeRegion> flooded_regions(const FloodLog& log, const Frame& fr);
// Without seeds, when largest_enclosed_region finds none: the clear regions (4-connected, the
// edge-touching ones included), largest first, at most `max`.
std::vector<FreeRegion> clear_regions(const cv::Mat& fill, const Frame& fr, std::size_t max);

// 7a. openings.cpp, close_openings_m: the outside a ball of the opening's half-width rolled in
// from the drawing's edge reaches, at pool_factor blocks; it is marked by apply_closure.
cv::Mat outside_closure(const cv::Mat& fill, const Frame& fr, int gap_radius_px, double width_m);
void apply_closure(cv::Mat& fill, cv::Mat& ink, const cv::Mat& outside, const Frame& fr);
std::vector<ClosedOpening> closed_openings(const cv::Mat& fill, const Frame& fr);

// 7b. leak.cpp. The narrowest opening a leaking flood passes (from the kWall and kClosed pixels
// of `fill`) and where the flood first reaches the drawing's edge.
Leak find_leak(const cv::Mat& fill, const Frame& fr, const std::vector<cv::Point>& seed_px,
               int gap_radius_px);

// 8. grow.cpp. The free mask (255): the flood grown back by radius_px geodesic 8-neighbour
// steps, never onto ink. Reuses `fill`'s buffer.
cv::Mat grow_flood(cv::Mat& fill, const cv::Mat& ink, int radius_px);

// 9. resample.cpp. A cell is free only if every pixel it overlaps is free (and inside the image).
artifacts::OccupancyGrid resample_free(const cv::Mat& free, const Frame& fr, double resolution_m);
// For each cell along one axis, the half-open range of finer units it overlaps; end > n marks a
// cell reaching past the source (its outside part counts as obstacle).
std::vector<std::pair<int, int>> cell_ranges(int cells, double units_per_cell);

// The leak analysis and the opening closure run on the fill mask pooled to about 2 cm blocks.
int pool_factor(const Frame& fr);

}  // namespace floorcast::maptools::plan_grid

#include "floorcast/maptools/plan_grid.hpp"

#include <algorithm>
#include <cmath>

#include "floorcast/core/error.hpp"
#include "floorcast/core/limits.hpp"
#include "floorcast/core/sha256.hpp"
#include "floorcast/maptools/bounds.hpp"
#include "ink_image.hpp"
#include "plan_grid/steps.hpp"

namespace floorcast::maptools {

void PlanGridOptions::validate() const {
  using core::limits::kCellSize;
  using core::limits::kCoordinate;
  kCellSize.check(pixel_size_m, "pixel size (--pixel-size, pixel_size_m)");
  if (resolution_m != 0) kCellSize.check(resolution_m, "grid resolution (--res, resolution_m)");
  if (resolution_m != 0 && resolution_m + 1e-12 < pixel_size_m)
    core::fail("resolution ", resolution_m, " m is finer than the print's pixel size ",
               pixel_size_m, " m: a grid cell must cover at least one pixel");
  if (!(ink_threshold > 0 && ink_threshold <= 1))
    core::fail("ink threshold ", ink_threshold, " must lie in (0, 1]");
  bounds::kSpeck.check(speck_size_m, "speck size (--speck)");
  bounds::kGapClose.check(gap_close_m, "gap to close (--gap-close, gap_close_m)");
  core::limits::kFloorLength.check(close_openings_m, "opening width (--close-openings)");
  if (!(fill_radius_m >= 0 && fill_radius_m <= 10))
    core::fail("fill radius (--fill-radius) ", fill_radius_m, " m must lie in [0, 10]");
  kCoordinate.check(origin_m.x, "origin x (--origin, origin_m)");
  kCoordinate.check(origin_m.y, "origin y (--origin, origin_m)");
  for (const core::Vec2& s : seeds) {
    kCoordinate.check(s.x, "seed x (--seed, seeds)");
    kCoordinate.check(s.y, "seed y (--seed, seeds)");
  }
  if (ink.active()) ink.validate();
  if (boundary && boundary->size() < 3)
    core::fail("boundary ring has ", boundary->size(), " points: a ring needs at least 3");
}

std::string PlanGridOptions::describe() const {
  std::string s =
      core::str_cat("pixel_size_m=", pixel_size_m, " resolution_m=", effective_resolution_m(),
                    " ink_threshold=", ink_threshold, " speck_size_m=", speck_size_m,
                    " gap_close_m=", gap_close_m, " crop=", crop ? 1 : 0, " origin_m=(", origin_m.x,
                    ",", origin_m.y, ") seeds=[");
  for (std::size_t i = 0; i < seeds.size(); ++i)
    s += core::str_cat(i ? "," : "", "(", seeds[i].x, ",", seeds[i].y, ")");
  s += "]";
  if (boundary) {
    // The ring's coordinates, hashed: a changed boundary file changes the provenance.
    std::string pts;
    for (const core::Vec2& v : *boundary) pts += core::str_cat(v.x, ",", v.y, ";");
    s += core::str_cat(" boundary=", boundary->size(), "pts:", core::sha256_hex(pts).substr(0, 16));
  }
  if (close_openings_m > 0) s += core::str_cat(" close_openings_m=", close_openings_m);
  if (open_doors) s += " open_doors=1";
  if (boundary && fill_radius_m > 0) s += core::str_cat(" fill_radius_m=", fill_radius_m);
  if (ink.active()) {
    s += " ink=";
    if (ink.automatic) s += "auto";
    for (std::size_t i = 0; i < ink.colours.size(); ++i)
      s += core::str_cat(i ? "," : "", ink.colours[i].hex());
    s += core::str_cat(" ink_tolerance=", ink.tolerance);
  }
  return s;
}

double PlanGridResult::free_fraction() const {
  return double(grid.count(artifacts::Cell::Free)) / double(grid.geometry().cell_count());
}

PlanGridResult build_plan_grid(const std::filesystem::path& image, const PlanGridOptions& opt) {
  using namespace plan_grid;
  opt.validate();
  const std::string name = image.string();
  PlanGridResult res;
  Darkness darkness;  // 1
  if (opt.ink.active())
    darkness.mat = ink::print_darkness(image, opt.ink, opt.pixel_size_m, res.inks_used);
  else
    darkness = read_darkness(image);
  cv::Mat ink = darkness.mat;
  res.image_width = ink.cols;
  res.image_height = ink.rows;
  threshold_ink(ink, opt.ink_threshold);  // 2
  // The options' bounds are absolute; these are relative to the print. Both are in pixels of at
  // most kSpeck / kCellSize.min = 1000 and kGapClose / kCellSize.min = 1000, so no int overflows.
  const int speck_px = int(std::ceil(opt.speck_size_m / opt.pixel_size_m - 1e-9));
  const int gap_px = gap_radius_px(opt.gap_close_m, opt.pixel_size_m);
  const auto extent = [&] {
    return core::str_cat(ink.cols, " x ", ink.rows, " px = ", ink.cols * opt.pixel_size_m, " x ",
                         ink.rows * opt.pixel_size_m, " m at ", opt.pixel_size_m, " m/px");
  };
  if (speck_px > std::max(ink.cols, ink.rows))
    core::fail(name, ": --speck ", opt.speck_size_m, " m (", speck_px,
               " px) is larger than the whole print (", extent(),
               "): it would remove every ink component; specks are dust and dots of mm to cm");
  if (2 * gap_px + 1 > std::min(ink.cols, ink.rows))
    core::fail(name, ": --gap-close ", opt.gap_close_m, " m needs a closing disc of ",
               2 * gap_px + 1, " px, larger than the print (", extent(),
               "): it would fill the whole drawing; gaps to close are mm to cm");
  const int ink_before = speck_px > 1 ? cv::countNonZero(ink) : 0;
  res.specks_removed = remove_specks(ink, speck_px);  // 3
  if (ink_before > 0 && cv::countNonZero(ink) == 0)
    core::fail(name, ": --speck ", opt.speck_size_m, " m removes all of the drawing (",
               res.specks_removed,
               " ink components, every one smaller than that on both sides); lower --speck "
               "(default 3cm) or check --pixel-size ",
               opt.pixel_size_m, " m");

  // 4. A view, not a copy: outside the crop there is only paper, so filters that look past the
  // view's edge see the same as they would at an image border of paper.
  const cv::Rect crop = drawing_window(ink, opt.crop, name, opt.ink_threshold, res.specks_removed);
  ink = ink(crop);
  res.crop_x = crop.x;
  res.crop_y = crop.y;
  res.crop_width = crop.width;
  res.crop_height = crop.height;
  const Frame fr{opt.pixel_size_m, ink.cols, ink.rows, opt.origin_m};

  if (opt.open_doors) res.doors_opened = open_doors(ink, fr);  // 4a
  if (opt.boundary) draw_boundary(ink, *opt.boundary, fr);     // 5

  const int r = gap_px;  // 6
  cv::Mat fill = close_gaps(ink, r);
  std::vector<cv::Point> seed_px =
      place_seeds(opt.seeds, ink, fill, fr, r, crop.tl(), opt.gap_close_m, name);
  if (seed_px.empty()) {
    const std::optional<cv::Point> best = largest_enclosed_region(fill, fr);
    if (!best) {
      // No region to choose: a preview of the clear space and the ink, with the candidates for
      // a seed, instead of a grid.
      res.no_region = true;
      res.candidates = clear_regions(fill, fr, 10);
      cv::Mat clear;
      cv::compare(fill, 0, clear, cv::CMP_EQ);
      res.grid = resample_free(clear, fr, opt.effective_resolution_m());
      return res;
    }
    seed_px.push_back(*best);
    res.seeds_m.push_back(fr.pixel_centre(seed_px[0].x, seed_px[0].y));
  } else {
    res.seeds_m = opt.seeds;
  }

  // 7. Each flood is logged, so that the regions it made are reported without labelling the print.
  FloodLog floods;
  bool leaks = fr.touches_edge(flood_from_seeds(fill, seed_px, &floods));
  if (leaks && opt.close_openings_m > 0) {
    // 7a. Close the outer openings, then flood again from the seeds. If the rolling ball
    // reaches a seed, an opening is wider than close_openings_m: nothing is closed, the leak
    // stands.
    const cv::Mat outside = outside_closure(fill, fr, r, opt.close_openings_m);
    const int f = pool_factor(fr);
    const bool reaches_seed = std::any_of(seed_px.begin(), seed_px.end(), [&](cv::Point s) {
      return outside.at<std::uint8_t>(s.y / f, s.x / f) != 0;
    });
    if (!reaches_seed) {
      fill.setTo(0, fill == kFlood);
      floods.clear();
      apply_closure(fill, ink, outside, fr);
      leaks = fr.touches_edge(flood_from_seeds(fill, seed_px, &floods));
      if (!leaks) res.closed_openings = closed_openings(fill, fr);
    }
  }
  if (leaks) res.leak = find_leak(fill, fr, seed_px, r);  // 7b
  if (!leaks && opt.boundary && opt.fill_radius_m > 0)    // 7c
    res.regions_added = flood_enclosed_regions(fill, fr, opt.fill_radius_m, &floods);
  if (!leaks) res.disconnected = flooded_regions(floods, fr);

  const cv::Mat free = grow_flood(fill, ink, r);                     // 8
  res.grid = resample_free(free, fr, opt.effective_resolution_m());  // 9
  return res;
}

}  // namespace floorcast::maptools

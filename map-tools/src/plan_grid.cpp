#include "floorcast/maptools/plan_grid.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "floorcast/core/error.hpp"
#include "floorcast/core/sha256.hpp"
#include "raster.hpp"

namespace floorcast {

void PlanGridOptions::validate() const {
  auto positive = [](double v, const char* what) {
    if (!std::isfinite(v) || v <= 0) fail(what, ": ", v, " must be a finite length > 0");
  };
  positive(pixel_size_m, "pixel size");
  if (resolution_m != 0) positive(resolution_m, "resolution");
  if (resolution_m != 0 && resolution_m + 1e-12 < pixel_size_m)
    fail("resolution ", resolution_m, " m is finer than the print's pixel size ", pixel_size_m,
         " m: a grid cell must cover at least one pixel");
  if (!(ink_threshold > 0 && ink_threshold <= 1))
    fail("ink threshold ", ink_threshold, " must lie in (0, 1]");
  if (!std::isfinite(speck_size_m) || speck_size_m < 0)
    fail("speck size ", speck_size_m, " must be >= 0");
  if (!std::isfinite(gap_close_m) || gap_close_m < 0)
    fail("gap close ", gap_close_m, " must be >= 0");
  if (!std::isfinite(close_openings_m) || close_openings_m < 0)
    fail("close openings ", close_openings_m, " must be a length >= 0");
  if (!std::isfinite(origin_m.x) || !std::isfinite(origin_m.y)) fail("origin must be finite");
  for (const Vec2& s : seeds)
    if (!std::isfinite(s.x) || !std::isfinite(s.y)) fail("seed point is not finite");
  if (boundary && boundary->size() < 3)
    fail("boundary ring has ", boundary->size(), " points: a ring needs at least 3");
}

std::string PlanGridOptions::describe() const {
  std::string s = str_cat("pixel_size_m=", pixel_size_m, " resolution_m=", effective_resolution_m(),
                          " ink_threshold=", ink_threshold, " speck_size_m=", speck_size_m,
                          " gap_close_m=", gap_close_m, " crop=", crop ? 1 : 0, " origin_m=(",
                          origin_m.x, ",", origin_m.y, ") seeds=[");
  for (std::size_t i = 0; i < seeds.size(); ++i)
    s += str_cat(i ? "," : "", "(", seeds[i].x, ",", seeds[i].y, ")");
  s += "]";
  if (boundary) {
    // The ring's coordinates, hashed: a changed boundary file changes the provenance.
    std::string pts;
    for (const Vec2& v : *boundary) pts += str_cat(v.x, ",", v.y, ";");
    s += str_cat(" boundary=", boundary->size(), "pts:", sha256_hex(pts).substr(0, 16));
  }
  if (close_openings_m > 0) s += str_cat(" close_openings_m=", close_openings_m);
  return s;
}

double PlanGridResult::free_fraction() const {
  return double(grid.count(Cell::Free)) / double(grid.geometry().cell_count());
}

namespace {

constexpr std::uint8_t kWall = 255;    // ink dilated by the gap radius
constexpr std::uint8_t kFlood = 128;   // reached from a seed
constexpr std::uint8_t kClosed = 200;  // an outer opening closed by close_openings_m

// Pixel <-> map frame for the (cropped) print of W x H pixels: continuous image coordinates
// (u right, v down, pixel (col, row) covers [col, col+1) x [row, row+1)) and map metres
// (x right, y up, the image's lower-left corner at `origin`). Rows flip here, once.
struct Frame {
  double p;
  int w, h;
  Vec2 origin;
  Vec2 to_map(double u, double v) const { return {origin.x + u * p, origin.y + (h - v) * p}; }
  cv::Point2d to_image(Vec2 m) const { return {(m.x - origin.x) / p, h - (m.y - origin.y) / p}; }
  Vec2 pixel_centre(int col, int row) const { return to_map(col + 0.5, row + 0.5); }
};

cv::Mat disc(int r) { return cv::getStructuringElement(cv::MORPH_ELLIPSE, {2 * r + 1, 2 * r + 1}); }

// Removes ink components whose bounding box is smaller than speck_px on both sides. Labelling
// a full print (65 M pixels) is the slowest step, so components are labelled on a copy pooled by
// k = speck_px (any ink in a k x k block): 8-connected ink stays connected when pooled, so each
// fine component lies inside one pooled one. A pooled component of at most 2 x 2 blocks is a
// candidate; its fine ink is measured exactly and removed when smaller than speck_px. (Ink
// within k pixels of other ink pools together with it and stays: a speck touching a wall is
// harmless.)
long remove_specks(cv::Mat& ink, int speck_px) {
  if (speck_px <= 1) return 0;
  const int k = speck_px;
  const int pw = (ink.cols + k - 1) / k, ph = (ink.rows + k - 1) / k;
  cv::Mat pooled(ph, pw, CV_8UC1, cv::Scalar(0));
  for (int r = 0; r < ink.rows; ++r) {
    const std::uint8_t* px = ink.ptr<std::uint8_t>(r);
    std::uint8_t* out = pooled.ptr<std::uint8_t>(r / k);
    for (int c0 = 0, b = 0; c0 < ink.cols; c0 += k, ++b) {
      std::uint8_t any = 0;
      for (int c = c0, e = std::min(ink.cols, c0 + k); c < e; ++c) any |= px[c];
      out[b] |= any;
    }
  }
  cv::Mat labels, stats, centroids;
  const int n = cv::connectedComponentsWithStats(pooled, labels, stats, centroids, 8, CV_32S);
  long removed = 0;
  for (int l = 1; l < n; ++l) {
    const int x = stats.at<int>(l, cv::CC_STAT_LEFT), y = stats.at<int>(l, cv::CC_STAT_TOP);
    const int w = stats.at<int>(l, cv::CC_STAT_WIDTH), h = stats.at<int>(l, cv::CC_STAT_HEIGHT);
    if (w > 2 || h > 2) continue;
    // Exact fine extent of the ink in this component's blocks.
    int x0 = ink.cols, y0 = ink.rows, x1 = -1, y1 = -1;
    for (int r = y * k; r < std::min(ink.rows, (y + h) * k); ++r) {
      const std::uint8_t* px = ink.ptr<std::uint8_t>(r);
      const int* lab = labels.ptr<int>(r / k);
      for (int c = x * k; c < std::min(ink.cols, (x + w) * k); ++c)
        if (px[c] && lab[c / k] == l)
          x0 = std::min(x0, c), x1 = std::max(x1, c), y0 = std::min(y0, r), y1 = std::max(y1, r);
    }
    if (x1 < 0 || std::max(x1 - x0 + 1, y1 - y0 + 1) >= speck_px) continue;
    ++removed;
    for (int r = y0; r <= y1; ++r) {
      std::uint8_t* px = ink.ptr<std::uint8_t>(r);
      const int* lab = labels.ptr<int>(r / k);
      for (int c = x0; c <= x1; ++c)
        if (lab[c / k] == l) px[c] = 0;
    }
  }
  return removed;
}

// Leak analysis and opening closure run on the wall mask pooled to about 2 cm blocks.
int pool_factor(const Frame& fr) { return std::max(1, int(std::lround(0.02 / fr.p))); }

// 255 where an f x f block holds no wall pixel.
cv::Mat pooled_clear(const cv::Mat& walls, int f) {
  const int cw = (walls.cols + f - 1) / f, ch = (walls.rows + f - 1) / f;
  cv::Mat clear(ch, cw, CV_8UC1, cv::Scalar(255));
  for (int r = 0; r < walls.rows; ++r) {
    const std::uint8_t* w = walls.ptr<std::uint8_t>(r);
    std::uint8_t* out = clear.ptr<std::uint8_t>(r / f);
    for (int c = 0; c < walls.cols; ++c)
      if (w[c]) out[c / f] = 0;
  }
  return clear;
}

// Closes the openings of the outer wall up to `width_m`: a ball of radius R (half the opening's
// clear width) rolled in from the drawing's edge cannot pass them, so everything within R of
// where it can roll (a morphological opening of the outside) is outside. That region's edge
// runs along the walls' outer faces and spans each narrower opening with an arc of radius R
// (bulging at most R - sqrt(R^2 - w^2/4) past the outer face). It is marked as wall in `fill`
// and as ink (apply_closure); distance-based, it never reaches past a wall into the building.
// Returns the closed outside at block resolution.
cv::Mat outside_closure(const cv::Mat& fill, const Frame& fr, int gap_radius_px, double width_m) {
  const int f = pool_factor(fr);
  const cv::Mat walls = fill == 255;
  const double radius = std::max(1.0, (width_m / 2 - gap_radius_px * fr.p) / (f * fr.p));
  // Beyond the drawing's edge is open paper: pad by more than the ball, so it can roll past
  // an opening that lies on the edge itself.
  const int pad = int(std::ceil(radius)) + 2;
  cv::Mat clear;
  cv::copyMakeBorder(pooled_clear(walls, f), clear, pad, pad, pad, pad, cv::BORDER_CONSTANT,
                     cv::Scalar(255));
  cv::Mat dist;
  cv::distanceTransform(clear, dist, cv::DIST_L2, cv::DIST_MASK_5);
  cv::Mat roll = dist > radius;  // where the ball's centre fits
  for (int c = 0; c < roll.cols; ++c)
    for (int r : {0, roll.rows - 1})
      if (roll.at<std::uint8_t>(r, c) == 255) cv::floodFill(roll, {c, r}, 128, nullptr, 0, 0, 4);
  for (int r = 0; r < roll.rows; ++r)
    for (int c : {0, roll.cols - 1})
      if (roll.at<std::uint8_t>(r, c) == 255) cv::floodFill(roll, {c, r}, 128, nullptr, 0, 0, 4);
  cv::Mat not_reached = roll != 128;
  cv::Mat to_outside;
  cv::distanceTransform(not_reached, to_outside, cv::DIST_L2, cv::DIST_MASK_5);
  // + 2 blocks: where the ball touches a dilated door jamb the two are tangent, and the
  // discrete cusp between them would leave a one-block channel.
  const cv::Mat outside = to_outside <= radius + 2;
  return outside(cv::Rect(pad, pad, clear.cols - 2 * pad, clear.rows - 2 * pad)).clone();
}

// Marks the closed outside's clear pixels (not the walls' dilation, so rooms along the outer
// walls keep their size) as kClosed in `fill` and as ink, which the growth never crosses.
void apply_closure(cv::Mat& fill, cv::Mat& ink, const cv::Mat& outside, const Frame& fr) {
  const int f = pool_factor(fr);
  for (int r = 0; r < fill.rows; ++r) {
    const std::uint8_t* o = outside.ptr<std::uint8_t>(r / f);
    std::uint8_t* fl = fill.ptr<std::uint8_t>(r);
    std::uint8_t* in = ink.ptr<std::uint8_t>(r);
    for (int c = 0; c < fill.cols; ++c)
      if (o[c / f] && fl[c] != kWall) fl[c] = kClosed, in[c] = 255;
  }
}

// Where the closed outside touches the seeds' new flood: one component per closed opening.
std::vector<ClosedOpening> closures(const cv::Mat& fill, const Frame& fr) {
  const int f = pool_factor(fr);
  const cv::Size size((fill.cols + f - 1) / f, (fill.rows + f - 1) / f);
  cv::Mat flood(size, CV_8UC1, cv::Scalar(0)), closed(size, CV_8UC1, cv::Scalar(0));
  for (int r = 0; r < fill.rows; ++r) {
    const std::uint8_t* fl = fill.ptr<std::uint8_t>(r);
    std::uint8_t* fo = flood.ptr<std::uint8_t>(r / f);
    std::uint8_t* co = closed.ptr<std::uint8_t>(r / f);
    for (int c = 0; c < fill.cols; ++c) {
      if (fl[c] == kFlood) fo[c / f] = 255;
      if (fl[c] == kClosed) co[c / f] = 255;
    }
  }
  cv::Mat near_flood, touch;
  cv::dilate(flood, near_flood, cv::Mat());
  cv::bitwise_and(near_flood, closed, touch);
  cv::Mat labels, stats, centroids;
  const int n = cv::connectedComponentsWithStats(touch, labels, stats, centroids, 8, CV_32S);
  std::vector<ClosedOpening> out;
  for (int l = 1; l < n; ++l) {
    const double w =
        std::hypot(stats.at<int>(l, cv::CC_STAT_WIDTH), stats.at<int>(l, cv::CC_STAT_HEIGHT));
    out.push_back(
        {fr.to_map((centroids.at<double>(l, 0) + 0.5) * f, (centroids.at<double>(l, 1) + 0.5) * f),
         w * f * fr.p});
  }
  return out;
}

// Union-find for the widest-path search.
struct DisjointSets {
  std::vector<int> parent;
  explicit DisjointSets(std::size_t n) : parent(n) { std::iota(parent.begin(), parent.end(), 0); }
  int find(int a) {
    while (parent[std::size_t(a)] != a) {
      parent[std::size_t(a)] = parent[std::size_t(parent[std::size_t(a)])];
      a = parent[std::size_t(a)];
    }
    return a;
  }
  void unite(int a, int b) { parent[std::size_t(find(a))] = find(b); }
};

// The narrowest opening on the widest path from the seeds to the drawing's edge (a maximin
// path: the bottleneck any leak must pass). Computed on a pooled copy of the wall mask (cells of
// f x f pixels, about 2 cm): clear pixels are activated in order of decreasing distance to the
// walls, joined with active neighbours, until a seed's set meets the edge's set; the pixel that
// joins them is the bottleneck and twice its clearance the opening's width.
Leak find_leak(const cv::Mat& walls, const Frame& fr, const std::vector<cv::Point>& seed_px,
               int gap_radius_px) {
  const int f = pool_factor(fr);
  const cv::Mat coarse_clear = pooled_clear(walls, f);
  const int cw = coarse_clear.cols, ch = coarse_clear.rows;
  cv::Mat dist;
  cv::distanceTransform(coarse_clear, dist, cv::DIST_L2, cv::DIST_MASK_5);
  const std::size_t n = std::size_t(cw) * std::size_t(ch);
  std::vector<int> order;
  order.reserve(n);
  for (std::size_t i = 0; i < n; ++i)
    if (coarse_clear.data[i]) order.push_back(int(i));
  const float* d = dist.ptr<float>(0);
  std::sort(order.begin(), order.end(), [d](int a, int b) { return d[a] > d[b]; });
  DisjointSets sets(n + 1);
  const int edge = int(n);
  std::vector<char> active(n, 0);
  std::vector<int> seeds;
  for (const cv::Point& s : seed_px) seeds.push_back((s.y / f) * cw + s.x / f);
  Leak leak{};
  for (int i : order) {
    active[std::size_t(i)] = 1;
    const int r = i / cw, c = i % cw;
    if (r == 0 || c == 0 || r == ch - 1 || c == cw - 1) sets.unite(i, edge);
    if (c > 0 && active[std::size_t(i - 1)]) sets.unite(i, i - 1);
    if (c < cw - 1 && active[std::size_t(i + 1)]) sets.unite(i, i + 1);
    if (r > 0 && active[std::size_t(i - cw)]) sets.unite(i, i - cw);
    if (r < ch - 1 && active[std::size_t(i + cw)]) sets.unite(i, i + cw);
    const int e = sets.find(edge);
    for (int s : seeds)
      if (active[std::size_t(s)] && sets.find(s) == e) {
        leak.location_m = fr.to_map((c + 0.5) * f, (r + 0.5) * f);
        // Clearance to the nearest wall cell centre, both sides, plus the gap dilation that
        // the wall mask added to the ink.
        leak.width_m = (2.0 * double(d[i]) * f + 2.0 * gap_radius_px) * fr.p;
        return leak;
      }
  }
  // The pooled walls seal the opening: it is narrower than one pooled cell.
  leak.location_m = fr.to_map(seed_px[0].x + 0.5, seed_px[0].y + 0.5);
  leak.width_m = (f + 2.0 * gap_radius_px) * fr.p;
  return leak;
}

cv::Point find_edge_pixel(const cv::Mat& m, std::uint8_t value) {
  for (int c = 0; c < m.cols; ++c) {
    if (m.at<std::uint8_t>(0, c) == value) return {c, 0};
    if (m.at<std::uint8_t>(m.rows - 1, c) == value) return {c, m.rows - 1};
  }
  for (int r = 0; r < m.rows; ++r) {
    if (m.at<std::uint8_t>(r, 0) == value) return {0, r};
    if (m.at<std::uint8_t>(r, m.cols - 1) == value) return {m.cols - 1, r};
  }
  return {0, 0};
}

// For each cell along one axis, the half-open pixel range it overlaps; end > n marks a cell
// reaching past the image (its outside part counts as obstacle).
std::vector<std::pair<int, int>> cell_ranges(int cells, double pixels_per_cell) {
  std::vector<std::pair<int, int>> out{std::size_t(cells)};
  constexpr double kEps = 1e-9;
  for (int i = 0; i < cells; ++i)
    out[std::size_t(i)] = {int(std::floor(i * pixels_per_cell + kEps)),
                           int(std::ceil((i + 1) * pixels_per_cell - kEps))};
  return out;
}

// A cell is free only if every pixel it overlaps is free (and inside the image).
OccupancyGrid resample_free(const cv::Mat& free, const Frame& fr, double res) {
  const double ppc = res / fr.p;
  const int cols = int(std::ceil(fr.w / ppc - 1e-9)), rows = int(std::ceil(fr.h / ppc - 1e-9));
  const GridGeometry g(rows, cols, res, fr.origin);
  const auto cr = cell_ranges(cols, ppc), rr = cell_ranges(rows, ppc);
  std::vector<std::uint8_t> cells(g.cell_count(), std::uint8_t(Cell::Occupied));
  std::vector<std::uint8_t> row_and(std::size_t(fr.w));
  for (int R = 0; R < rows; ++R) {
    const auto [k0, k1] = rr[std::size_t(R)];
    if (k1 > fr.h) continue;
    std::fill(row_and.begin(), row_and.end(), std::uint8_t(255));
    for (int k = k0; k < k1; ++k) {
      const std::uint8_t* px = free.ptr<std::uint8_t>(fr.h - 1 - k);  // k counts up from the bottom
      for (int c = 0; c < fr.w; ++c) row_and[std::size_t(c)] &= px[c];
    }
    std::uint8_t* out = cells.data() + std::size_t(R) * std::size_t(cols);
    for (int C = 0; C < cols; ++C) {
      const auto [c0, c1] = cr[std::size_t(C)];
      if (c1 > fr.w) continue;
      bool all = true;
      for (int c = c0; c < c1 && all; ++c) all = row_and[std::size_t(c)] != 0;
      if (all) out[C] = std::uint8_t(Cell::Free);
    }
  }
  return OccupancyGrid(g, std::move(cells));
}

}  // namespace

OccupancyGrid resample_grid(const OccupancyGrid& grid, double resolution_m) {
  const GridGeometry& fg = grid.geometry();
  if (!std::isfinite(resolution_m) || resolution_m + 1e-12 < fg.resolution_m())
    fail("resolution ", resolution_m, " m is finer than the grid's ", fg.resolution_m(), " m");
  const double ppc = resolution_m / fg.resolution_m();
  const int cols = int(std::ceil(fg.cols() / ppc - 1e-9)),
            rows = int(std::ceil(fg.rows() / ppc - 1e-9));
  const GridGeometry g(rows, cols, resolution_m, fg.origin_m());
  const auto cr = cell_ranges(cols, ppc), rr = cell_ranges(rows, ppc);
  std::vector<std::uint8_t> cells(g.cell_count());
  for (int R = 0; R < rows; ++R)
    for (int C = 0; C < cols; ++C) {
      bool occupied = false, unknown = false;
      const auto [r0, r1] = rr[std::size_t(R)];
      const auto [c0, c1] = cr[std::size_t(C)];
      if (r1 > fg.rows() || c1 > fg.cols()) occupied = true;
      for (int r = r0; r < std::min(r1, fg.rows()) && !occupied; ++r)
        for (int c = c0; c < std::min(c1, fg.cols()); ++c) {
          const Cell v = grid.at({r, c});
          occupied |= v == Cell::Occupied;
          unknown |= v == Cell::Unknown;
        }
      cells[g.linear({R, C})] = std::uint8_t(occupied  ? Cell::Occupied
                                             : unknown ? Cell::Unknown
                                                       : Cell::Free);
    }
  return OccupancyGrid(g, std::move(cells));
}

PlanGridResult build_plan_grid(const std::filesystem::path& image, const PlanGridOptions& opt) {
  opt.validate();
  const std::string name = image.string();
  const double p = opt.pixel_size_m;
  cv::Mat ink = read_darkness(image);
  PlanGridResult res{OccupancyGrid(GridGeometry(1, 1, 1.0)), {}, {}, {}, ink.cols, ink.rows};
  // In place: the darkness buffer becomes the ink mask (no second 65 MB image).
  cv::threshold(ink, ink, std::ceil(opt.ink_threshold * 255.0) - 1.0, 255, cv::THRESH_BINARY);
  res.specks_removed = remove_specks(ink, int(std::ceil(opt.speck_size_m / p - 1e-9)));

  cv::Rect crop(0, 0, ink.cols, ink.rows);
  if (opt.crop) {
    crop = cv::boundingRect(ink);
    if (crop.area() == 0)
      fail(name, ": no drawing found: no pixel is darker than the ink threshold ",
           opt.ink_threshold, " (after removing ", res.specks_removed, " specks)");
    // A view, not a copy: outside the crop there is only paper, so filters that look past the
    // view's edge see the same as they would at an image border of paper.
    ink = ink(crop);
  }
  res.crop_x = crop.x;
  res.crop_y = crop.y;
  res.crop_width = crop.width;
  res.crop_height = crop.height;
  const Frame fr{p, ink.cols, ink.rows, opt.origin_m};

  if (opt.boundary) {
    // Everything outside the ring is obstacle, and the ring itself is a wall. fillPoly with
    // 8 fractional bits keeps sub-pixel vertex positions.
    constexpr int kShift = 8;
    std::vector<cv::Point> pts;
    for (const Vec2& v : *opt.boundary) {
      // OpenCV puts pixel centres at integer coordinates, ours at +0.5. A ring running along
      // the drawing's extent (the usual outline) is clamped onto the edge pixels.
      const cv::Point2d q = fr.to_image(v);
      const double x = std::clamp(q.x - 0.5, 0.0, fr.w - 1.0),
                   y = std::clamp(q.y - 0.5, 0.0, fr.h - 1.0);
      pts.emplace_back(int(std::lround(x * (1 << kShift))), int(std::lround(y * (1 << kShift))));
    }
    cv::Mat inside(ink.size(), CV_8UC1, cv::Scalar(0));
    cv::fillPoly(inside, std::vector<std::vector<cv::Point>>{pts}, cv::Scalar(255), cv::LINE_8,
                 kShift);
    cv::polylines(inside, std::vector<std::vector<cv::Point>>{pts}, true, cv::Scalar(0), 1,
                  cv::LINE_8, kShift);
    cv::Mat outside;
    cv::bitwise_not(inside, outside);
    cv::bitwise_or(ink, outside, ink);
  }

  // Closing breaks: a gap of up to 2r pixels between ink ends is sealed in the dilated mask.
  const int r = int(std::ceil(opt.gap_close_m / p / 2.0 - 1e-9));
  cv::Mat fill;
  if (r > 0)
    cv::dilate(ink, fill, disc(r));
  else
    fill = ink.clone();

  // Seeds: map frame -> pixel; a seed near a wall (inside the dilation but not on ink) moves
  // to the nearest clear pixel.
  std::vector<cv::Point> seed_px;
  for (const Vec2& s : opt.seeds) {
    const cv::Point2d q = fr.to_image(s);
    const int col = int(std::floor(q.x)), row = int(std::floor(q.y));
    if (col < 0 || row < 0 || col >= fr.w || row >= fr.h) {
      const Vec2 lo = fr.to_map(0, fr.h), hi = fr.to_map(fr.w, 0);
      fail(name, ": seed (", s.x, ", ", s.y, ") m lies outside the drawing, which spans [", lo.x,
           ", ", hi.x, "] x [", lo.y, ", ", hi.y, "] m");
    }
    if (ink.at<std::uint8_t>(row, col))
      fail(name, ": seed (", s.x, ", ", s.y, ") m is inside a wall (pixel column ", col + crop.x,
           ", row ", row + crop.y, " of the print)");
    cv::Point best(-1, -1);
    double best_d = 1e300;
    const int reach = 2 * r + 2;
    for (int dy = -reach; dy <= reach; ++dy)
      for (int dx = -reach; dx <= reach; ++dx) {
        const int x = col + dx, y = row + dy;
        if (x < 0 || y < 0 || x >= fr.w || y >= fr.h || fill.at<std::uint8_t>(y, x) == kWall)
          continue;
        const double dd = dx * dx + dy * dy;
        if (dd < best_d) best_d = dd, best = {x, y};
      }
    if (best.x < 0)
      fail(name, ": seed (", s.x, ", ", s.y, ") m is closer than ", opt.gap_close_m,
           " m to walls on every side");
    seed_px.push_back(best);
  }

  cv::Rect flood_box;
  if (!seed_px.empty()) {
    for (const cv::Point& s : seed_px) {
      if (fill.at<std::uint8_t>(s) == kFlood) continue;
      cv::Rect box;
      cv::floodFill(fill, s, kFlood, &box, 0, 0, 4);
      flood_box = flood_box.area() ? (flood_box | box) : box;
    }
    res.seeds_m = opt.seeds;
  } else {
    // The largest enclosed region: label the clear pixels once (4-connected, as the flood),
    // keep the largest component whose bounding box stays off the drawing's edge (a component
    // touches the edge exactly when its box does), and flood it from a pixel of its top row.
    cv::Mat clear, labels, stats, centroids;
    cv::compare(fill, 0, clear, cv::CMP_EQ);
    const int n = cv::connectedComponentsWithStats(clear, labels, stats, centroids, 4, CV_32S);
    clear.release();
    cv::Point best(-1, -1);
    int best_area = 0, best_label = -1;
    for (int l = 1; l < n; ++l) {
      const int x = stats.at<int>(l, cv::CC_STAT_LEFT), y = stats.at<int>(l, cv::CC_STAT_TOP);
      const int w = stats.at<int>(l, cv::CC_STAT_WIDTH), h = stats.at<int>(l, cv::CC_STAT_HEIGHT);
      if (x == 0 || y == 0 || x + w == fr.w || y + h == fr.h) continue;
      if (stats.at<int>(l, cv::CC_STAT_AREA) > best_area)
        best_area = stats.at<int>(l, cv::CC_STAT_AREA), best_label = l;
    }
    if (best_label > 0) {
      const int y = stats.at<int>(best_label, cv::CC_STAT_TOP);
      const int* row = labels.ptr<int>(y);
      for (int c = stats.at<int>(best_label, cv::CC_STAT_LEFT); c < fr.w; ++c)
        if (row[c] == best_label) {
          best = {c, y};
          break;
        }
    }
    if (best.x < 0)
      fail(name,
           ": no enclosed region: every clear pixel is connected to the drawing's edge; give "
           "seed points and close the outline (--boundary)");
    cv::floodFill(fill, best, kFlood, &flood_box, 0, 0, 4);
    seed_px.push_back(best);
    res.seeds_m.push_back(fr.pixel_centre(best.x, best.y));
  }

  const bool leaks = flood_box.x == 0 || flood_box.y == 0 ||
                     flood_box.x + flood_box.width == fr.w ||
                     flood_box.y + flood_box.height == fr.h;
  bool leaks_now = leaks;
  if (leaks && opt.close_openings_m > 0) {
    // Close the outer openings, then flood again from the seeds. If the rolling ball reaches
    // a seed, an opening is wider than close_openings_m: nothing is closed, the leak stands.
    const cv::Mat outside = outside_closure(fill, fr, r, opt.close_openings_m);
    const int f = pool_factor(fr);
    const bool reaches_seed = std::any_of(seed_px.begin(), seed_px.end(), [&](cv::Point s) {
      return outside.at<std::uint8_t>(s.y / f, s.x / f) != 0;
    });
    if (!reaches_seed) {
      fill.setTo(0, fill == kFlood);
      apply_closure(fill, ink, outside, fr);
      flood_box = {};
      for (const cv::Point& s : seed_px) {
        if (fill.at<std::uint8_t>(s) != 0) continue;
        cv::Rect box;
        cv::floodFill(fill, s, kFlood, &box, 0, 0, 4);
        flood_box = flood_box.area() ? (flood_box | box) : box;
      }
      leaks_now = flood_box.x == 0 || flood_box.y == 0 || flood_box.x + flood_box.width == fr.w ||
                  flood_box.y + flood_box.height == fr.h;
      if (!leaks_now) res.closed_openings = closures(fill, fr);
    }
  }
  if (leaks_now) {
    cv::Mat walls = (fill == kWall) | (fill == kClosed);
    Leak leak = find_leak(walls, fr, seed_px, r);
    const cv::Point e = find_edge_pixel(fill, kFlood);
    leak.edge_m = fr.pixel_centre(e.x, e.y);
    res.leak = leak;
  }

  // Grow the flood back by r pixel steps (8-neighbour, geodesic: never across ink), so rooms
  // keep their drawn size up to the ink, corners included, while a sealed gap stays sealed:
  // the growth reaches at most r steps into it, and the outside stays outside.
  // (In place, one scratch buffer: fresh 65 MB images cost more in page faults than the passes.)
  cv::Mat& free = fill;
  cv::compare(fill, kFlood, free, cv::CMP_EQ);
  cv::Mat grown(free.size(), CV_8UC1);
  for (int k = 0; k < r; ++k) {
    cv::dilate(free, grown, cv::Mat());
    grown.setTo(0, ink);
    std::swap(free, grown);
  }
  res.grid = resample_free(free, fr, opt.effective_resolution_m());
  return res;
}

std::string render_grid_preview(const OccupancyGrid& grid, const std::vector<Vec2>& seeds,
                                const std::optional<Leak>& leak,
                                const std::vector<ClosedOpening>& closed) {
  const GridGeometry& g = grid.geometry();
  const int longest = std::max(g.rows(), g.cols());
  const int s = std::clamp(800 / std::max(1, longest), 1, 16);  // small grids are magnified
  cv::Mat img(g.rows(), g.cols(), CV_8UC3);
  for (int r = 0; r < g.rows(); ++r) {
    cv::Vec3b* out = img.ptr<cv::Vec3b>(g.rows() - 1 - r);
    for (int c = 0; c < g.cols(); ++c) {
      const Cell v = grid.at({r, c});
      out[c] = v == Cell::Free       ? cv::Vec3b(255, 255, 255)
               : v == Cell::Occupied ? cv::Vec3b(60, 60, 60)
                                     : cv::Vec3b(170, 150, 150);
    }
  }
  if (s > 1) cv::resize(img, img, {}, s, s, cv::INTER_NEAREST);
  auto to_px = [&](Vec2 m) {
    return cv::Point(int((m.x - g.origin_m().x) / g.resolution_m() * s),
                     int((g.height_m() - (m.y - g.origin_m().y)) / g.resolution_m() * s));
  };
  const int mark = std::max(3, longest * s / 150);
  for (const Vec2& seed : seeds) cv::circle(img, to_px(seed), mark, {0, 170, 0}, cv::FILLED);
  if (leak) {
    const int radius = std::max(mark * 2, int(leak->width_m / g.resolution_m() * s / 2));
    cv::circle(img, to_px(leak->location_m), radius, {0, 0, 255}, std::max(2, mark / 2));
    cv::line(img, to_px(leak->location_m), to_px(leak->edge_m), {0, 0, 255}, std::max(1, mark / 3));
  }
  for (const ClosedOpening& o : closed)
    cv::circle(img, to_px(o.centre_m),
               std::max(mark * 2, int(o.width_m / g.resolution_m() * s / 2)), {200, 0, 200},
               std::max(2, mark / 2));
  std::vector<std::uint8_t> buf;
  if (!cv::imencode(".png", img, buf)) fail("preview: PNG encoding failed");
  return std::string(buf.begin(), buf.end());
}

}  // namespace floorcast

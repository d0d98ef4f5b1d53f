// Coloured prints: decode in colour, cluster the inks, assign pixels, describe each ink.
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "floorcast/core/error.hpp"
#include "floorcast/core/file_io.hpp"
#include "floorcast/rosmap/image_decode.hpp"
#include "ink_image.hpp"

namespace floorcast::maptools {

void InkSelection::validate() const {
  if (!(tolerance >= 1 && tolerance <= 200))
    core::fail("ink tolerance (--ink-tolerance, ink_tolerance) ", tolerance,
               " must lie in [1, 200] (RGB distance; default 48)");
}

const char* to_string(LayerGuess g) {
  switch (g) {
    case LayerGuess::Walls:
      return "walls";
    case LayerGuess::Dimensions:
      return "dimensions";
    case LayerGuess::Doors:
      return "doors";
    case LayerGuess::Furniture:
      return "furniture";
    case LayerGuess::Text:
      return "text";
    case LayerGuess::Unknown:
      break;
  }
  return "unknown";
}

namespace {
std::string pct(double f) {
  char b[16];
  std::snprintf(b, sizeof b, "%.0f %%", 100 * f);
  return b;
}
}  // namespace

std::string InkLayer::reason() const {
  switch (guess) {
    case LayerGuess::Walls:
      return "long straight double lines: " + pct(long_runs) + " in runs >= 1.5 m, " + pct(paired) +
             " of them paired";
    case LayerGuess::Dimensions:
      return "long single lines: " + pct(long_runs) + " in runs >= 1.5 m, " + pct(paired) +
             " paired";
    case LayerGuess::Doors:
      return "arcs and leaves: " + pct(open_mid) + " in open shapes of 0.5..2.6 m";
    case LayerGuess::Furniture:
      return "small closed shapes: " + pct(closed);
    case LayerGuess::Text:
      return "text-sized blobs: " + pct(small) + " in shapes under 30 cm";
    case LayerGuess::Unknown:
      break;
  }
  return "runs " + pct(long_runs) + ", paired " + pct(paired) + ", small " + pct(small) +
         ", open " + pct(open_mid) + ", closed " + pct(closed);
}

const InkLayer& PrintLayers::walls(const std::string& name) const {
  const InkLayer* best = nullptr;
  for (const InkLayer& l : layers)
    if (l.guess == LayerGuess::Walls && (!best || l.wall_score > best->wall_score)) best = &l;
  if (best) return *best;
  std::string list;
  for (const InkLayer& l : layers)
    list += core::str_cat(list.empty() ? "" : "; ", l.colour.hex(), " ", to_string(l.guess));
  core::fail(name,
             ": --ink auto found no ink that looks like walls (long straight double lines) "
             "among ",
             layers.size(), " inks (", list.empty() ? "none" : list,
             "); run `map-tools layers` and give the wall colour with --ink #rrggbb");
}

namespace ink {
namespace {

// Paper minus colour, and the segment's geometry per ink: d = paper - ink, |d|^2.
struct Seg {
  int d[3];
  double len2, inv;
};

std::vector<Seg> segments(const std::vector<InkColour>& inks) {
  std::vector<Seg> s;
  for (const InkColour& k : inks) {
    Seg g{{255 - k.b, 255 - k.g, 255 - k.r}, 0, 0};  // BGR order, as the pixels
    g.len2 = double(g.d[0]) * g.d[0] + double(g.d[1]) * g.d[1] + double(g.d[2]) * g.d[2];
    g.inv = g.len2 > 0 ? 1.0 / g.len2 : 0;
    s.push_back(g);
  }
  return s;
}

// The nearest segment to v = paper - pixel: its index (or -1 beyond tol2) and coverage t.
// On a near tie the ink the pixel lies nearer the end of wins (a gray ink's pixel lies on the
// black segment too, at its middle).
struct Hit {
  int k = -1;
  double t = 0;
};
Hit nearest(const int v[3], const std::vector<Seg>& segs, double tol2) {
  const double vv = double(v[0]) * v[0] + double(v[1]) * v[1] + double(v[2]) * v[2];
  Hit best;
  double best_d2 = tol2;
  for (std::size_t k = 0; k < segs.size(); ++k) {
    const Seg& s = segs[k];
    const double dp = double(v[0]) * s.d[0] + double(v[1]) * s.d[1] + double(v[2]) * s.d[2];
    const double t = dp * s.inv;
    double d2;
    if (t <= 0) {
      d2 = vv;
    } else if (t >= 1) {
      const double a = v[0] - s.d[0], b = v[1] - s.d[1], c = v[2] - s.d[2];
      d2 = a * a + b * b + c * c;
    } else {
      d2 = std::max(0.0, vv - dp * t);
    }
    if (best.k < 0 ? d2 <= best_d2 : d2 < best_d2 - 4.0) {
      best = {int(k), std::clamp(t, 0.0, 1.0)};
      best_d2 = d2;
    } else if (best.k >= 0 && d2 <= best_d2 + 4.0 && t > best.t) {
      best = {int(k), std::clamp(t, 0.0, 1.0)};
      best_d2 = std::min(best_d2, d2);
    }
  }
  return best;
}

// Runs a per-pixel function over a BGR image with a one-colour cache (prints are mostly paper and
// long runs of one colour).
template <class F>
void per_pixel(const cv::Mat& bgr, cv::Mat& out, F&& f) {
  out.create(bgr.size(), CV_8UC1);
  for (int r = 0; r < bgr.rows; ++r) {
    const std::uint8_t* p = bgr.ptr<std::uint8_t>(r);
    std::uint8_t* o = out.ptr<std::uint8_t>(r);
    std::uint32_t last = 0xffffff;
    std::uint8_t last_v = 0;
    for (int c = 0; c < bgr.cols; ++c, p += 3) {
      const std::uint32_t key =
          std::uint32_t(p[0]) | std::uint32_t(p[1]) << 8 | std::uint32_t(p[2]) << 16;
      if (key != last) {
        last = key;
        const int v[3] = {255 - p[0], 255 - p[1], 255 - p[2]};
        last_v = f(v);
      }
      o[c] = last_v;
    }
  }
}

}  // namespace

ColourPrint decode_colour(const std::string& bytes, const std::string& name) {
  rosmap::DecodedImage d = rosmap::decode_image_checked(bytes, name);
  cv::Mat img(d.height(), d.width(),
              CV_MAKETYPE(d.bytes_per_sample() == 2 ? CV_16U : CV_8U, d.channels()), d.row(0),
              d.row_bytes());
  if (img.depth() == CV_16U) img.convertTo(img, CV_8U, 1.0 / 257.0);
  ColourPrint out;
  switch (img.channels()) {
    case 1: cv::cvtColor(img, out.mat, cv::COLOR_GRAY2BGR); break;
    case 3:
      out.mat = img;
      if (d.bytes_per_sample() == 1) out.source = std::move(d);
      break;
    case 4:
      out.mat.create(img.size(), CV_8UC3);
      // Over white paper: c' = 255 - (255 - c) a / 255, so a transparent pixel is paper.
      for (int r = 0; r < img.rows; ++r) {
        const std::uint8_t* p = img.ptr<std::uint8_t>(r);
        std::uint8_t* o = out.mat.ptr<std::uint8_t>(r);
        for (int c = 0; c < img.cols; ++c, p += 4, o += 3)
          for (int k = 0; k < 3; ++k)
            o[k] = std::uint8_t(255 - ((255 - p[k]) * p[3] + 127) / 255);
      }
      break;
    default: core::fail(name, ": unsupported channel count ", img.channels());
  }
  return out;
}

ColourPrint read_colour(const std::filesystem::path& path) {
  return decode_colour(core::read_file(path, std::size_t{1} << 32), path.string());
}

std::vector<InkColour> cluster_inks(const cv::Mat& bgr, double tolerance, int step) {
  constexpr int kBins = 1 << 15;
  struct Bin {
    long n = 0;
    long long s[3] = {0, 0, 0};
  };
  std::vector<Bin> h(kBins);
  const double tol2 = tolerance * tolerance;
  step = std::max(1, step);
  for (int r = 0; r < bgr.rows; r += step) {
    const std::uint8_t* p = bgr.ptr<std::uint8_t>(r);
    for (int c = 0; c < bgr.cols; c += step, p += 3 * step) {
      if ((p[0] & p[1] & p[2]) == 255) continue;
      Bin& b = h[(p[0] >> 3) | (p[1] >> 3) << 5 | (p[2] >> 3) << 10];
      ++b.n;
      b.s[0] += p[0], b.s[1] += p[1], b.s[2] += p[2];
    }
  }
  struct Cand {
    long n;
    int v[3];  // paper - mean colour, BGR
  };
  std::vector<Cand> cands;
  long total = 0;
  for (const Bin& b : h) {
    if (b.n == 0) continue;
    Cand c{b.n, {}};
    double vv = 0;
    for (int k = 0; k < 3; ++k) {
      c.v[k] = 255 - int(std::lround(double(b.s[k]) / double(b.n)));
      vv += double(c.v[k]) * c.v[k];
    }
    if (vv < 4 * tol2) continue;  // a pale shade: the end of no segment
    cands.push_back(c);
    total += b.n;
  }
  std::sort(cands.begin(), cands.end(), [](const Cand& a, const Cand& b) { return a.n > b.n; });
  struct Ink {
    int v[3];
    long n;
  };
  std::vector<Ink> inks;
  auto seg_of = [](const int v[3]) {
    InkColour k{std::uint8_t(255 - v[2]), std::uint8_t(255 - v[1]), std::uint8_t(255 - v[0])};
    return segments({k}).front();
  };
  for (const Cand& c : cands) {
    bool placed = false;
    for (Ink& k : inks) {
      const std::vector<Seg> s{seg_of(k.v)};
      const Hit shade = nearest(c.v, s, tol2);
      const double len = std::sqrt(s[0].len2);
      if (shade.k == 0) {
        // On the segment paper-k, or past its end: past it (by more than the tolerance), the
        // candidate is the ink's darker end and replaces it.
        const double dp =
            double(c.v[0]) * s[0].d[0] + double(c.v[1]) * s[0].d[1] + double(c.v[2]) * s[0].d[2];
        if (dp * s[0].inv * len > len + tolerance) std::copy(c.v, c.v + 3, k.v);
        k.n += c.n;
        placed = true;
        break;
      }
      // k on the segment paper-c: k was a shade of c.
      const std::vector<Seg> sc{seg_of(c.v)};
      if (nearest(k.v, sc, tol2).k == 0) {
        std::copy(c.v, c.v + 3, k.v);
        k.n += c.n;
        placed = true;
        break;
      }
    }
    // A mixture where strokes of two inks overlap: paper - c = a d_i + b d_j with a, b >= 0
    // and a + b <= 1 (both coverages), within the tolerance.
    for (std::size_t i = 0; i < inks.size() && !placed; ++i)
      for (std::size_t j = i + 1; j < inks.size() && !placed; ++j) {
        const int* di = inks[i].v;
        const int* dj = inks[j].v;
        double aa = 0, ab = 0, bb = 0, av = 0, bv = 0;
        for (int q = 0; q < 3; ++q) {
          aa += double(di[q]) * di[q], ab += double(di[q]) * dj[q], bb += double(dj[q]) * dj[q];
          av += double(di[q]) * c.v[q], bv += double(dj[q]) * c.v[q];
        }
        const double det = aa * bb - ab * ab;
        if (std::abs(det) < 1e-6) continue;
        const double a = (av * bb - bv * ab) / det, b = (bv * aa - av * ab) / det;
        if (a < 0.1 || b < 0.1 || a + b > 1.2) continue;
        double r2 = 0;
        for (int q = 0; q < 3; ++q) {
          const double e = c.v[q] - a * di[q] - b * dj[q];
          r2 += e * e;
        }
        placed = r2 <= tol2;
      }
    if (!placed && inks.size() < 64) inks.push_back({{c.v[0], c.v[1], c.v[2]}, c.n});
  }
  std::sort(inks.begin(), inks.end(), [](const Ink& a, const Ink& b) { return a.n > b.n; });
  std::vector<InkColour> out;
  for (const Ink& k : inks)
    if (double(k.n) >= 0.002 * double(total) && out.size() < 32)
      out.push_back(
          {std::uint8_t(255 - k.v[2]), std::uint8_t(255 - k.v[1]), std::uint8_t(255 - k.v[0])});
  return out;
}

cv::Mat label_inks(const cv::Mat& bgr, const std::vector<InkColour>& inks, double tolerance,
                   double min_coverage) {
  if (inks.size() > 254) core::fail("label_inks: at most 254 inks");
  const std::vector<Seg> segs = segments(inks);
  const double tol2 = tolerance * tolerance;
  cv::Mat out;
  per_pixel(bgr, out, [&](const int v[3]) -> std::uint8_t {
    const Hit h = nearest(v, segs, tol2);
    return h.k >= 0 && h.t >= min_coverage ? std::uint8_t(h.k + 1) : 0;
  });
  return out;
}

cv::Mat ink_darkness(const cv::Mat& bgr, const std::vector<InkColour>& selected,
                     const std::vector<InkColour>& palette, double tolerance) {
  std::vector<InkColour> all = selected;
  // The other inks compete for their pixels (unless one is the same as a selected colour).
  for (const InkColour& p : palette) {
    bool same = false;
    for (const InkColour& s : selected) {
      const double d = std::hypot(double(p.r) - s.r, double(p.g) - s.g, double(p.b) - s.b);
      same = same || d <= tolerance;
    }
    if (!same) all.push_back(p);
  }
  const std::vector<Seg> segs = segments(all);
  const int n_sel = int(selected.size());
  const double tol2 = tolerance * tolerance;
  cv::Mat out;
  per_pixel(bgr, out, [&](const int v[3]) -> std::uint8_t {
    const Hit h = nearest(v, segs, tol2);
    return h.k >= 0 && h.k < n_sel ? std::uint8_t(std::lround(255.0 * h.t)) : 0;
  });
  return out;
}

namespace {

// Pixels of `mask` in runs along rows of at least `len` (255), and of those the ones with a
// parallel run `lo..hi` pixels away across the rows (the other line of a double line).
void long_runs(const cv::Mat& mask, int len, int lo, int hi, cv::Mat& runs, cv::Mat& paired) {
  runs = cv::Mat::zeros(mask.size(), CV_8UC1);
  for (int r = 0; r < mask.rows; ++r) {
    const std::uint8_t* m = mask.ptr<std::uint8_t>(r);
    std::uint8_t* o = runs.ptr<std::uint8_t>(r);
    for (int c = 0; c < mask.cols;) {
      if (!m[c]) {
        ++c;
        continue;
      }
      int e = c;
      while (e < mask.cols && m[e]) ++e;
      if (e - c >= len) std::fill(o + c, o + e, 255);
      c = e;
    }
  }
  // Across: per column, bands of consecutive run rows; a band is paired when the band before or
  // after it starts lo..hi rows away.
  paired = cv::Mat::zeros(mask.size(), CV_8UC1);
  std::vector<int> band_start(mask.cols, -1), prev_end(mask.cols, -1000000),
      prev_start(mask.cols, -1);
  std::vector<char> prev_paired(mask.cols, 0);
  auto close_band = [&](int c, int end) {  // band [band_start, end) in column c just ended
    const int s = band_start[c];
    const bool with_prev = s - prev_end[c] >= lo && s - prev_end[c] <= hi;
    if (with_prev) {
      for (int r = s; r < end; ++r) paired.at<std::uint8_t>(r, c) = 255;
      if (!prev_paired[c] && prev_start[c] >= 0)
        for (int r = prev_start[c]; r < prev_end[c]; ++r) paired.at<std::uint8_t>(r, c) = 255;
    }
    prev_paired[c] = with_prev;
    prev_start[c] = s;
    prev_end[c] = end;
    band_start[c] = -1;
  };
  for (int r = 0; r <= mask.rows; ++r) {
    const std::uint8_t* o = r < mask.rows ? runs.ptr<std::uint8_t>(r) : nullptr;
    for (int c = 0; c < mask.cols; ++c) {
      const bool on = o && o[c];
      if (on && band_start[c] < 0) band_start[c] = r;
      if (!on && band_start[c] >= 0) close_band(c, r);
    }
  }
}

}  // namespace

InkLayer describe_layer(const cv::Mat& mask, double p, bool shapes) {
  InkLayer l;
  l.pixels = cv::countNonZero(mask);
  if (l.pixels == 0) return l;
  const double n = double(l.pixels);
  const int len = std::max(20, int(std::lround(1.5 / p)));
  const int lo = std::max(2, int(std::lround(0.03 / p))),
            hi = std::max(lo + 1, int(std::lround(0.6 / p)));
  cv::Mat hr, hp, vr, vp, t;
  long_runs(mask, len, lo, hi, hr, hp);
  cv::transpose(mask, t);
  long_runs(t, len, lo, hi, vr, vp);
  cv::transpose(vr, t), vr = t.clone();
  cv::transpose(vp, t), vp = t.clone();
  cv::bitwise_or(hr, vr, hr);
  cv::bitwise_or(hp, vp, hp);
  const double runs = cv::countNonZero(hr);
  l.long_runs = runs / n;
  l.paired = runs > 0 ? cv::countNonZero(hp) / runs : 0;
  l.wall_score = l.long_runs * l.paired;
  if (!shapes) {
    l.guess = l.long_runs >= 0.5 && l.paired >= 0.5 ? LayerGuess::Walls
              : l.long_runs >= 0.3                  ? LayerGuess::Dimensions
                                                    : LayerGuess::Unknown;
    return l;
  }

  // Components (8-connected) and the holes they enclose (4-connected background not touching
  // the border).
  cv::Mat labels, stats, cent;
  const int nc = cv::connectedComponentsWithStats(mask, labels, stats, cent, 8, CV_32S);
  std::vector<char> closed(std::size_t(nc), 0);
  {
    cv::Mat bg, hl, hs, hc;
    cv::compare(mask, 0, bg, cv::CMP_EQ);
    const int nh = cv::connectedComponentsWithStats(bg, hl, hs, hc, 4, CV_32S);
    const int min_hole = std::max(4, int(std::lround((0.05 / p) * (0.05 / p))));
    for (int h = 1; h < nh; ++h) {
      const int x = hs.at<int>(h, cv::CC_STAT_LEFT), y = hs.at<int>(h, cv::CC_STAT_TOP);
      const int w = hs.at<int>(h, cv::CC_STAT_WIDTH), hh = hs.at<int>(h, cv::CC_STAT_HEIGHT);
      if (x == 0 || y == 0 || x + w == mask.cols || y + hh == mask.rows) continue;
      if (hs.at<int>(h, cv::CC_STAT_AREA) < min_hole) continue;
      const int* row = hl.ptr<int>(y);
      int c = x;
      while (c < x + w && row[c] != h) ++c;
      if (c > 0) {
        const int owner = labels.at<int>(y, c - 1);
        if (owner > 0) closed[std::size_t(owner)] = 1;
      }
    }
  }
  double small = 0, open_mid = 0, closed_small = 0;
  for (int k = 1; k < nc; ++k) {
    const double area = stats.at<int>(k, cv::CC_STAT_AREA);
    const double side =
        std::max(stats.at<int>(k, cv::CC_STAT_WIDTH), stats.at<int>(k, cv::CC_STAT_HEIGHT)) * p;
    if (side < 0.3)
      small += area;
    else if (closed[std::size_t(k)] && side < 3.0)
      closed_small += area;
    else if (!closed[std::size_t(k)] && side >= 0.5 && side <= 2.6)
      open_mid += area;
  }
  l.small = small / n;
  l.open_mid = open_mid / n;
  l.closed = closed_small / n;
  l.guess = l.long_runs >= 0.5 && l.paired >= 0.5 ? LayerGuess::Walls
            : l.small >= 0.6                      ? LayerGuess::Text
            : l.closed >= 0.5                     ? LayerGuess::Furniture
            : l.open_mid >= 0.5                   ? LayerGuess::Doors
            : l.long_runs >= 0.3                  ? LayerGuess::Dimensions
                                                  : LayerGuess::Unknown;
  return l;
}

}  // namespace ink

namespace {

// One panel per ink (the print first): the layer in its colour on white, shrunk so that no
// stroke vanishes (a panel pixel is ink when any print pixel under it is), with a caption.
std::string render_contact_sheet(const cv::Mat& bgr, const cv::Mat& labels, const PrintLayers& pl) {
  constexpr int kPanel = 480, kCaption = 28, kCols = 3;
  const double s = double(kPanel) / std::max(bgr.cols, bgr.rows);
  const cv::Size sz(std::max(1, int(bgr.cols * s)), std::max(1, int(bgr.rows * s)));
  const int panels = 1 + int(pl.layers.size());
  const int rows = (panels + kCols - 1) / kCols;
  cv::Mat sheet(rows * (kPanel + kCaption + 8), kCols * (kPanel + 8), CV_8UC3,
                cv::Scalar(235, 235, 235));
  auto place = [&](int i, const cv::Mat& img, const std::string& caption) {
    const int x = (i % kCols) * (kPanel + 8) + 4, y = (i / kCols) * (kPanel + kCaption + 8) + 4;
    img.copyTo(sheet(cv::Rect(x, y, img.cols, img.rows)));
    cv::putText(sheet, caption, {x + 2, y + kPanel + 20}, cv::FONT_HERSHEY_SIMPLEX, 0.55,
                cv::Scalar(0, 0, 0), 1, cv::LINE_AA);
  };
  cv::Mat small;
  cv::resize(bgr, small, sz, 0, 0, cv::INTER_AREA);
  place(0, small, "print " + std::to_string(pl.width) + " x " + std::to_string(pl.height) + " px");
  for (std::size_t k = 0; k < pl.layers.size(); ++k) {
    const InkLayer& l = pl.layers[k];
    cv::Mat m;
    cv::compare(labels, int(k + 1), m, cv::CMP_EQ);
    cv::resize(m, m, sz, 0, 0, cv::INTER_AREA);
    cv::Mat panel(sz, CV_8UC3, cv::Scalar(255, 255, 255));
    panel.setTo(cv::Scalar(l.colour.b, l.colour.g, l.colour.r), m > 0);
    char cap[96];
    std::snprintf(cap, sizeof cap, "%s  %.1f %%  %s", l.colour.hex().c_str(), 100 * l.share,
                  to_string(l.guess));
    place(int(k) + 1, panel, cap);
  }
  std::vector<std::uint8_t> buf;
  if (!cv::imencode(".png", sheet, buf)) core::fail("layers: PNG encoding failed");
  return std::string(buf.begin(), buf.end());
}

}  // namespace

namespace ink {

PrintLayers analyse(const cv::Mat& bgr, double pixel_size_m, double tolerance, cv::Mat* labels_out,
                    bool shapes) {
  InkSelection{{}, false, tolerance}.validate();
  PrintLayers pl;
  pl.width = bgr.cols;
  pl.height = bgr.rows;
  const std::vector<InkColour> inks = cluster_inks(bgr, tolerance);
  const cv::Mat labels = label_inks(bgr, inks, tolerance, 0.35);
  for (std::size_t k = 0; k < inks.size(); ++k) {
    cv::Mat m;
    cv::compare(labels, int(k + 1), m, cv::CMP_EQ);
    InkLayer l = describe_layer(m, pixel_size_m, shapes);
    l.colour = inks[k];
    pl.ink_pixels += l.pixels;
    pl.layers.push_back(l);
  }
  for (InkLayer& l : pl.layers) l.share = pl.ink_pixels ? double(l.pixels) / pl.ink_pixels : 0;
  std::vector<std::size_t> order(pl.layers.size());
  for (std::size_t i = 0; i < order.size(); ++i) order[i] = i;
  std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) {
    return pl.layers[a].pixels > pl.layers[b].pixels;
  });
  // Relabel so that label k + 1 is layers[k] after sorting.
  std::vector<InkLayer> sorted;
  std::array<std::uint8_t, 256> map{};
  for (std::size_t i = 0; i < order.size(); ++i) {
    sorted.push_back(pl.layers[order[i]]);
    map[order[i] + 1] = std::uint8_t(i + 1);
  }
  pl.layers = std::move(sorted);
  if (labels_out) {
    const cv::Mat lut(1, 256, CV_8UC1, map.data());
    cv::LUT(labels, lut, *labels_out);
  }
  return pl;
}

cv::Mat print_darkness(const std::filesystem::path& image, const InkSelection& sel,
                       double pixel_size_m, std::vector<InkColour>& chosen) {
  sel.validate();
  const ColourPrint print = read_colour(image);
  const cv::Mat& bgr = print.mat;
  std::vector<InkColour> palette;
  if (sel.automatic) {
    // The wall guess needs only the runs; the shapes (two labellings of the whole print per
    // ink, most of --ink auto's time) only when no ink looks like walls, for the message that
    // names every ink's guess.
    PrintLayers pl = analyse(bgr, pixel_size_m, sel.tolerance, nullptr, false);
    if (std::none_of(pl.layers.begin(), pl.layers.end(),
                     [](const InkLayer& l) { return l.guess == LayerGuess::Walls; }))
      pl = analyse(bgr, pixel_size_m, sel.tolerance, nullptr, true);
    chosen = {pl.walls(image.string()).colour};
    for (const InkLayer& l : pl.layers) palette.push_back(l.colour);
  } else {
    chosen = sel.colours;
    palette = cluster_inks(bgr, sel.tolerance, 2);
  }
  return ink_darkness(bgr, chosen, palette, sel.tolerance);
}

}  // namespace ink

PrintLayers analyse_print_layers(const std::filesystem::path& image, double pixel_size_m,
                                 double tolerance, std::string* contact_sheet) {
  const ink::ColourPrint print = ink::read_colour(image);
  const cv::Mat& bgr = print.mat;
  cv::Mat labels;
  PrintLayers pl = ink::analyse(bgr, pixel_size_m, tolerance, &labels);
  if (contact_sheet) *contact_sheet = render_contact_sheet(bgr, labels, pl);
  return pl;
}

}  // namespace floorcast::maptools

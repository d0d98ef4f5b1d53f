#include "exports.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>
#include <numbers>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "architect.hpp"
#include "dxf_export.hpp"
#include "floorcast/core/atomic_file.hpp"
#include "floorcast/core/error.hpp"

namespace floorcast::campus {
namespace {

constexpr double kPxPerM = 100.0;  // 1 px = 1 cm

std::string two_digits(int id) {
  char b[8];
  std::snprintf(b, sizeof b, "%02d", id);
  return b;
}

// Shortest decimal that round-trips to 4 decimals: 12.5 not 12.5000.
std::string num(double v, int decimals = 4) {
  char b[64];
  std::snprintf(b, sizeof b, "%.*f", decimals, v);
  std::string s = b;
  if (s.find('.') != std::string::npos) {
    while (s.back() == '0') s.pop_back();
    if (s.back() == '.') s.pop_back();
  }
  if (s == "-0") s = "0";
  return s;
}

BulgeRing shifted(const BulgeRing& r) {
  BulgeRing out = r;
  for (Vertex& v : out) v.p = to_map(v.p);
  return out;
}

BulgeRing reversed(const BulgeRing& r) {
  // Walking the ring backwards, the edge v[i+1] -> v[i] carries minus the bulge of v[i] -> v[i+1].
  BulgeRing out;
  const std::size_t n = r.size();
  for (std::size_t k = 0; k < n; ++k) {
    const std::size_t i = (n - k) % n;         // vertex index walked backwards
    const std::size_t prev = (i + n - 1) % n;  // the edge prev -> i becomes i -> prev
    out.push_back({r[i].p, -r[prev].bulge});
  }
  return out;
}

double bbox_distance(const BulgeRing& ring, core::Vec2 p) {
  double x0 = 1e18, y0 = 1e18, x1 = -1e18, y1 = -1e18;
  for (const core::Vec2& v : flatten(ring, 0.05)) {
    x0 = std::min(x0, v.x), y0 = std::min(y0, v.y), x1 = std::max(x1, v.x), y1 = std::max(y1, v.y);
  }
  const double dx = std::max({x0 - p.x, 0.0, p.x - x1}), dy = std::max({y0 - p.y, 0.0, p.y - y1});
  return std::hypot(dx, dy);
}

double units_per_m(const std::string& u) {
  if (u == "m") return 1.0;
  if (u == "cm") return 100.0;
  if (u == "mm") return 1000.0;
  core::fail("campus-gen: unknown unit ", u);
}
int unit_decimals(const std::string& u) { return u == "m" ? 4 : u == "cm" ? 2 : 1; }

// One ring set in the module's CSV form.
std::string csv_of(const ModuleDesign& m, const std::vector<BulgeRing>& rings) {
  const double k = units_per_m(m.csv_units);
  const int dec = unit_decimals(m.csv_units);
  const std::string z = num(m.floor * 3.6 * k, dec);  // storey height 3.6 m, as CAD gives it
  std::string out;
  bool arcs = false;
  for (const auto& r : rings)
    for (const Vertex& v : r) arcs = arcs || v.bulge != 0.0;
  if (m.form == CsvForm::Keyed) {
    out += m.csv_z ? "polyline,x,y,z" : "polyline,x,y";
    if (arcs) out += ",bulge";
    out += "\n";
    int id = 1;
    for (const auto& r : rings) {
      // The closing vertex is repeated (as a closed CAD polyline exports), with bulge 0.
      for (std::size_t i = 0; i <= r.size(); ++i) {
        const Vertex& v = r[i % r.size()];
        out += std::to_string(id) + "," + num(v.p.x * k, dec) + "," + num(v.p.y * k, dec);
        if (m.csv_z) out += "," + z;
        if (arcs) out += "," + num(i == r.size() ? 0.0 : v.bulge, 8);
        out += "\n";
      }
      ++id;
    }
    return out;
  }
  // Plain corner export: arcs become nodes 5 cm apart (what Polyfit gives), rings separated by
  // blank lines.
  if (m.csv_header) out += m.csv_z ? "X,Y,Z\n" : "X,Y\n";
  bool first = true;
  for (const auto& r : rings) {
    if (!first) out += "\n";
    first = false;
    Polyline p = flatten(r, 0.05);
    p.pop_back();  // flatten repeats the first point
    if (m.repeat_first) p.push_back(p.front());
    for (core::Vec2 v : p) {
      out += num(v.x * k, dec) + "," + num(v.y * k, dec);
      if (m.csv_z) out += "," + z;
      out += "\n";
    }
  }
  return out;
}

// Map frame (metres, y up) to print pixel-edge coordinates (pixel (r, c) covers [c, c+1) x
// [r, r+1), y down).
core::Vec2 px(const ModuleDesign& m, core::Vec2 map) {
  const double hm = m.height_m + 2 * kStrokeHalfWidthM;
  return {m.margin_px[0] + map.x * kPxPerM, m.margin_px[1] + (hm - map.y) * kPxPerM};
}

// An anti-aliased stroke with round caps: a pixel's ink is its centre's coverage by the disc-swept
// segment, approximated by clamp(half_width + 0.5 - distance, 0, 1) (a box filter across the
// edge). Unlike OpenCV's LINE_AA, whose fringe reaches about 0.7 px past the stroke, this keeps
// an axis-aligned 2 px stroke on a pixel boundary exactly 2 px wide, so the drawing's extent (and
// with it the crop origin) is exact to the pixel.
void stroke(cv::Mat& img, core::Vec2 a, core::Vec2 b, double half_width = 1.0) {
  const double reach = half_width + 0.5;
  const int c0 = std::max(0, int(std::floor(std::min(a.x, b.x) - reach)));
  const int c1 = std::min(img.cols - 1, int(std::ceil(std::max(a.x, b.x) + reach)));
  const int r0 = std::max(0, int(std::floor(std::min(a.y, b.y) - reach)));
  const int r1 = std::min(img.rows - 1, int(std::ceil(std::max(a.y, b.y) + reach)));
  const core::Vec2 d = b - a;
  const double len2 = dot(d, d);
  for (int r = r0; r <= r1; ++r) {
    auto* row = img.ptr<unsigned char>(r);
    for (int c = c0; c <= c1; ++c) {
      const core::Vec2 p{c + 0.5, r + 0.5};
      const double t = len2 > 0 ? std::clamp(dot(p - a, d) / len2, 0.0, 1.0) : 0.0;
      const double dist = norm(p - (a + t * d));
      const double ink = std::clamp(reach - dist, 0.0, 1.0);
      const auto v = static_cast<unsigned char>(std::lround(255.0 * (1.0 - ink)));
      row[c] = std::min(row[c], v);
    }
  }
}

}  // namespace

RectilinearPlan plan_of(const ModuleDesign& m) {
  return RectilinearPlan({0, 0, m.width_m, m.height_m}, m.walls);
}

void validate(const ModuleDesign& m, const RectilinearPlan& plan) {
  const std::string where = "campus-gen: module " + std::to_string(m.id) + " (" + m.name + "): ";
  if (m.width_m > 49.98 || m.height_m > 49.98) core::fail(where, "larger than 50 m x 50 m");
  if (plan.free_components() != 1)
    core::fail(where, "free space has ", plan.free_components(), " components, expected 1");
  (void)plan.free_rings();  // throws when two boundaries touch
  for (const BulgeRing& r : m.curved) {
    for (core::Vec2 p : flatten(r, 0.05)) {
      if (!plan.is_free(p, 0.45))
        core::fail(where, "curved obstacle too close to a wall at ", p.x, ",", p.y);
    }
  }
  for (std::size_t i = 0; i < m.curved.size(); ++i) {
    for (std::size_t j = i + 1; j < m.curved.size(); ++j) {
      for (core::Vec2 p : flatten(m.curved[i], 0.05)) {
        for (core::Vec2 q : flatten(m.curved[j], 0.2)) {
          if (norm(p - q) < 0.5)
            core::fail(where, "curved obstacles ", i, " and ", j, " touch at ", p.x, ",", p.y);
        }
      }
    }
  }
  for (core::Vec2 s : m.seeds) {
    if (!plan.is_free(s, 0.3)) core::fail(where, "seed ", s.x, ",", s.y, " not in free space");
  }
}

cv::Size drawing_size(const ModuleDesign& m) {
  return {int(std::lround((m.width_m + 2 * kStrokeHalfWidthM) * kPxPerM)),
          int(std::lround((m.height_m + 2 * kStrokeHalfWidthM) * kPxPerM))};
}

cv::Mat render_print(const ModuleDesign& m, const RectilinearPlan& plan, Rng& rng,
                     const PrintStyle& style) {
  const cv::Size d = drawing_size(m);
  cv::Mat img(m.margin_px[1] + d.height + m.margin_px[3], m.margin_px[0] + d.width + m.margin_px[2],
              CV_8UC1, cv::Scalar(255));
  // Walls: the outline of their union, stroke by stroke, some stopping short of a corner as a
  // CAD print does when the polyline was not closed there.
  for (const Polyline& ring : plan.wall_rings()) {
    const std::size_t n = ring.size();
    for (std::size_t i = 0; i < n; ++i) {
      core::Vec2 a = to_map(ring[i]), b = to_map(ring[(i + 1) % n]);
      const double len_px = norm(b - a) * kPxPerM;
      if (rng.uniform() < style.corner_gap_probability && len_px > 30.0) {
        // Cap of this stroke ends d - 1 px before the corner, the next stroke covers 1 px of
        // it: a visible gap of d - 2 = 2..4 px, below map-tools' 5 cm closing length.
        const double dpx = 4.0 + rng.below(3);
        b = b - (dpx / len_px) * (b - a);
      }
      stroke(img, px(m, a), px(m, b));
    }
  }
  for (const BulgeRing& r : m.curved) {
    const Polyline p = flatten(r, 0.01);
    for (std::size_t i = 0; i + 1 < p.size(); ++i)
      stroke(img, px(m, to_map(p[i])), px(m, to_map(p[i + 1])));
  }
  // Stray marks: specks and short dashes inside rooms, clear of walls and furniture.
  const int marks =
      style.stray_marks_min + rng.below(style.stray_marks_max - style.stray_marks_min + 1);
  for (int k = 0, tries = 0; k < marks && tries < 10000; ++tries) {
    const core::Vec2 g{rng.uniform(0, m.width_m), rng.uniform(0, m.height_m)};
    if (!plan.is_free(g, 0.5)) continue;
    bool clear = true;
    for (const BulgeRing& r : m.curved) clear = clear && bbox_distance(r, g) > 0.5;
    if (!clear) continue;
    // Pixel centre (speck) or pixel corner (2 x 2 speck), or a short slanted scratch: all under
    // 3 px across, the size map-tools removes as specks by default.
    const core::Vec2 c = px(m, to_map(g));
    const core::Vec2 centre{std::floor(c.x) + 0.5, std::floor(c.y) + 0.5};
    const int kind = rng.below(3);
    if (kind == 0) {
      stroke(img, centre, centre, 0.8);
    } else if (kind == 1) {
      stroke(img, centre + core::Vec2{0.5, 0.5}, centre + core::Vec2{0.5, 0.5}, 1.0);
    } else {
      const double ang = rng.uniform(0, 2 * std::numbers::pi);
      stroke(img, centre, centre + core::Vec2{std::cos(ang), std::sin(ang)}, 0.5);
    }
    ++k;
  }
  return img;
}

std::string walls_csv(const ModuleDesign& m) {
  // The obstacles' corners (appendix VI, step 3, traced polylines): every wall piece, pillar and
  // shelf as the closed rectangle it was drawn as (they touch and overlap at junctions, as CAD
  // wall rectangles do), then the curved obstacles with their arcs. Free space is the outline
  // (boundary.csv) minus their union.
  std::vector<BulgeRing> rings;
  for (const Rect& r : m.walls) {
    rings.push_back(
        shifted({{{r.x0, r.y0}, 0}, {{r.x1, r.y0}, 0}, {{r.x1, r.y1}, 0}, {{r.x0, r.y1}, 0}}));
  }
  for (const BulgeRing& r : m.curved) rings.push_back(shifted(r));
  // CAD keeps whatever direction a polyline was drawn in: some exports have every ring reversed.
  if (m.id % 4 == 2) {
    for (auto& r : rings) r = reversed(r);
  }
  return csv_of(m, rings);
}

std::string boundary_csv(const ModuleDesign& m) {
  const BulgeRing outline{
      {{0, 0}, 0}, {{m.width_m, 0}, 0}, {{m.width_m, m.height_m}, 0}, {{0, m.height_m}, 0}};
  return csv_of(m, {shifted(outline)});
}

std::string building_yaml(const CampusDesign& c) {
  auto pt = [](core::Vec2 p) { return "[" + num(p.x) + ", " + num(p.y) + "]"; };
  std::string y;
  y += "# The building manifest (format: docs/formats.md#buildingyaml, campus: docs/campus.md).\n";
  y += "# Written by tools/campus-gen (deterministic); the module sources beside it are its\n";
  y += "# \"CAD exports\". Map frame per module: x right, y up, metres, origin at the print's\n";
  y += "# cropped lower-left corner.\n";
  y += "format_version: 1\n";
  y += "name: " + c.name + "\n";
  y += "robot_radius_m: 0.17      # Roomba 500/600: 0.34 m diameter\n";
  y += "clearance_m: 0.03\n";
  y += "defaults:\n";
  y += "  pixel_size_m: 0.01        # prints at 1 px = 1 cm\n";
  y += "  resolution_m: 0.05\n";
  y += "  gap_close_m: 0.05\n";
  y += "modules:\n";
  for (const ModuleDesign& m : c.modules) {
    const std::string nn = two_digits(m.id);
    y += "  - id: " + std::to_string(m.id) + "\n";
    y += "    name: \"" + m.name + "\"\n";
    y += "    plan: modules/" + nn + "/plan.png\n";
    y += "    walls: modules/" + nn + "/walls.csv\n";
    y += "    boundary: modules/" + nn + "/boundary.csv\n";
    y += "    csv_units: " + m.csv_units + "\n";
    y += "    floor: " + std::to_string(m.floor) + "\n";
    y += "    building_offset_m: " + pt(m.building_offset_m) + "\n";
    y += "    seeds: [";
    for (std::size_t i = 0; i < m.seeds.size(); ++i) y += (i ? ", " : "") + pt(to_map(m.seeds[i]));
    y += "]\n";
  }
  y += "portals:\n";
  for (const PortalDesign& p : c.portals) {
    y += "  - id: " + p.id + "\n";
    y += "    kind: " + p.kind + "\n";
    y += "    from: {module: " + std::to_string(p.from) + ", segment: [" + pt(to_map(p.from_a)) +
         ", " + pt(to_map(p.from_b)) + "]}\n";
    y += "    to: {module: " + std::to_string(p.to) + ", segment: [" + pt(to_map(p.to_a)) + ", " +
         pt(to_map(p.to_b)) + "]}\n";
  }
  return y;
}

std::string wav_notes(const std::vector<Note>& notes, int sample_rate) {
  double end = 0;
  for (const Note& n : notes) end = std::max(end, n.start_s + n.length_s);
  const std::size_t count = std::size_t(std::ceil(end * sample_rate));
  std::vector<double> mix(count, 0.0);
  for (const Note& n : notes) {
    const std::size_t s0 = std::size_t(n.start_s * sample_rate);
    const std::size_t len = std::size_t(n.length_s * sample_rate);
    for (std::size_t i = 0; i < len && s0 + i < count; ++i) {
      const double t = double(i) / sample_rate;
      // A bell: fundamental plus a softer octave, 5 ms attack, exponential decay, 10 ms fade out.
      const double env = std::min(1.0, t / 0.005) * std::exp(-t / (n.length_s * 0.35)) *
                         std::min(1.0, (n.length_s - t) / 0.01);
      const double w = 2 * std::numbers::pi * n.hz * t;
      mix[s0 + i] += env * (std::sin(w) + 0.3 * std::sin(2 * w)) / 1.3;
    }
  }
  std::string out;
  auto u32 = [&](std::uint32_t v) {
    for (int k = 0; k < 4; ++k) out.push_back(char((v >> (8 * k)) & 0xff));
  };
  auto u16 = [&](std::uint16_t v) {
    out.push_back(char(v & 0xff));
    out.push_back(char(v >> 8));
  };
  const std::uint32_t data_bytes = std::uint32_t(count * 2);
  out += "RIFF";
  u32(36 + data_bytes);
  out += "WAVEfmt ";
  u32(16);
  u16(1);  // PCM
  u16(1);  // mono
  u32(std::uint32_t(sample_rate));
  u32(std::uint32_t(sample_rate * 2));
  u16(2);
  u16(16);
  out += "data";
  u32(data_bytes);
  for (double v : mix) {
    const long s = std::lround(std::clamp(v * 0.6, -1.0, 1.0) * 32767.0);
    u16(std::uint16_t(std::int16_t(s)));
  }
  return out;
}

std::vector<std::pair<std::string, std::vector<Note>>> sound_cues() {
  // A major arpeggio on A5: one note per quarter of the route, the full chord on arrival; "lost"
  // falls a fifth twice, low, so it cannot be mistaken for progress.
  const double a = 880.0, cs = 1108.73, e = 1318.51, a6 = 1760.0;
  return {
      {"progress-25", {{a, 0.0, 0.35}}},
      {"progress-50", {{a, 0.0, 0.3}, {cs, 0.18, 0.35}}},
      {"progress-75", {{a, 0.0, 0.3}, {cs, 0.18, 0.3}, {e, 0.36, 0.35}}},
      {"progress-100",
       {{a, 0.0, 0.3}, {cs, 0.15, 0.3}, {e, 0.30, 0.3}, {a6, 0.45, 0.8}, {a, 0.45, 0.8}}},
      {"lost", {{660.0, 0.0, 0.3}, {440.0, 0.3, 0.45}, {660.0, 0.9, 0.3}, {440.0, 1.2, 0.45}}},
  };
}

void write_png(const std::filesystem::path& path, const cv::Mat& img) {
  std::vector<unsigned char> png;
  if (!cv::imencode(".png", img, png, {cv::IMWRITE_PNG_COMPRESSION, 9}))
    core::fail("campus-gen: PNG encoding failed for ", path.string());
  core::write_file_atomically(
      path, std::string_view(reinterpret_cast<const char*>(png.data()), png.size()));
}

void write_campus(const CampusDesign& c, const std::filesystem::path& out, std::uint64_t seed,
                  bool architect_prints, bool wall_colour_doors) {
  for (const ModuleDesign& m : c.modules) {
    const RectilinearPlan plan = plan_of(m);
    validate(m, plan);
    const std::filesystem::path dir = out / "modules" / two_digits(m.id);
    std::filesystem::create_directories(dir);
    Rng rng(seed * 1000003ULL + std::uint64_t(m.id));  // per module: one module changes alone
    const cv::Mat img = render_print(m, plan, rng);
    write_png(dir / "plan.png", img);
    if (architect_prints) {
      // Its own draws: the clean print's stay as they were without this option.
      Rng arch_rng(seed * 1000003ULL + std::uint64_t(m.id) + 0x5eedULL);
      Rng doors_rng = arch_rng;  // the same furniture and labels
      write_png(dir / "architect.png", render_architect_print(m, plan, img, arch_rng));
      if (wall_colour_doors)
        write_png(dir / "architect-doors.png",
                  render_architect_print(m, plan, img, doors_rng, true));
    }
    core::write_file_atomically(dir / "walls.csv", walls_csv(m));
    core::write_file_atomically(dir / "boundary.csv", boundary_csv(m));
    core::write_file_atomically(dir / "plan.dxf", module_dxf(m, plan));
  }
  core::write_file_atomically(out / "building.yaml", building_yaml(c));
}

void write_sounds(const std::filesystem::path& dir) {
  std::filesystem::create_directories(dir);
  for (const auto& [name, notes] : sound_cues()) {
    core::write_file_atomically(dir / (name + ".wav"), wav_notes(notes));
  }
}

void write_overview(const CampusDesign& c, const std::filesystem::path& png) {
  const double s = 10.0;  // px per metre
  std::map<int, double> floor_h;
  double width = 0;
  for (const ModuleDesign& m : c.modules) {
    floor_h[m.floor] = std::max(floor_h[m.floor], m.height_m);
    width = std::max(width, m.building_offset_m.x + m.width_m);
  }
  std::map<int, double> floor_y;  // top of each floor's band, highest floor first
  double y = 10;
  for (auto it = floor_h.rbegin(); it != floor_h.rend(); ++it) {
    floor_y[it->first] = y + 30;
    y += 30 + it->second * s + 20;
  }
  cv::Mat img(int(y), int(width * s + 20), CV_8UC3, cv::Scalar(255, 255, 255));
  auto at = [&](const ModuleDesign& m, core::Vec2 g) {
    const double base = floor_y[m.floor] + floor_h[m.floor] * s;
    return cv::Point(int(std::lround((10 + (m.building_offset_m.x + g.x) * s) * 16)),
                     int(std::lround((base - (m.building_offset_m.y + g.y) * s) * 16)));
  };
  for (const auto& [f, top] : floor_y) {
    cv::putText(img, "floor " + std::to_string(f), cv::Point(10, int(top) - 8),
                cv::FONT_HERSHEY_SIMPLEX, 0.6, cv::Scalar(0, 0, 0), 1, cv::LINE_AA);
  }
  for (const ModuleDesign& m : c.modules) {
    const RectilinearPlan plan = plan_of(m);
    for (const Polyline& ring : plan.wall_rings()) {
      std::vector<cv::Point> pts;
      for (core::Vec2 p : ring) pts.push_back(at(m, p));
      cv::polylines(img, pts, true, cv::Scalar(40, 40, 40), 1, cv::LINE_AA, 4);
    }
    for (const BulgeRing& r : m.curved) {
      std::vector<cv::Point> pts;
      for (core::Vec2 p : flatten(r, 0.1)) pts.push_back(at(m, p));
      cv::polylines(img, pts, true, cv::Scalar(40, 40, 40), 1, cv::LINE_AA, 4);
    }
    for (core::Vec2 sd : m.seeds)
      cv::circle(img, at(m, sd), 3 << 4, cv::Scalar(0, 160, 0), cv::FILLED, cv::LINE_AA, 4);
    const cv::Point label = at(m, {1.0, m.height_m - 1.0});
    cv::putText(img, two_digits(m.id), cv::Point(label.x / 16, label.y / 16 + 14),
                cv::FONT_HERSHEY_SIMPLEX, 0.5, cv::Scalar(160, 60, 0), 1, cv::LINE_AA);
  }
  for (const PortalDesign& p : c.portals) {
    const ModuleDesign& m = c.modules[std::size_t(p.from)];
    const cv::Scalar colour = p.kind == "lift" ? cv::Scalar(0, 0, 220) : cv::Scalar(220, 120, 0);
    cv::line(img, at(m, p.from_a), at(m, p.from_b), colour, 4, cv::LINE_AA, 4);
    const ModuleDesign& n = c.modules[std::size_t(p.to)];
    cv::line(img, at(n, p.to_a), at(n, p.to_b), colour, 4, cv::LINE_AA, 4);
  }
  std::vector<unsigned char> buf;
  cv::imencode(".png", img, buf, {cv::IMWRITE_PNG_COMPRESSION, 9});
  core::write_file_atomically(
      png, std::string_view(reinterpret_cast<const char*>(buf.data()), buf.size()));
}

}  // namespace floorcast::campus

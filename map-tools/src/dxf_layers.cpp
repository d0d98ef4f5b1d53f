// `map-tools layers PLAN.dxf`: what each layer holds, a guess of its role, and a contact sheet.
#include <algorithm>
#include <cmath>
#include <cstdio>

#include "floorcast/core/error.hpp"
#include "floorcast/core/file_io.hpp"
#include "floorcast/maptools/dxf_maps.hpp"
#include "floorcast/picture/picture.hpp"
#include "floorcast/picture/text.hpp"

namespace floorcast::maptools {
namespace {

using core::Vec2;

double median(std::vector<double> v) {
  if (v.empty()) return 0;
  std::nth_element(v.begin(), v.begin() + std::ptrdiff_t(v.size() / 2), v.end());
  return v[v.size() / 2];
}

double area_of(const std::vector<Vec2>& r) {
  double a = 0;
  for (std::size_t i = 0, j = r.size() - 1; i < r.size(); j = i++)
    a += (r[j].x * r[i].y - r[i].x * r[j].y);
  return std::abs(a) / 2;
}
double perimeter(const std::vector<Vec2>& r, bool closed) {
  double p = 0;
  for (std::size_t i = 1; i < r.size(); ++i) p += norm(r[i] - r[i - 1]);
  if (closed && r.size() > 2) p += norm(r.front() - r.back());
  return p;
}
double extent(const std::vector<Vec2>& r) {
  Vec2 lo{1e300, 1e300}, hi{-1e300, -1e300};
  for (const Vec2& v : r)
    lo = {std::min(lo.x, v.x), std::min(lo.y, v.y)},
    hi = {std::max(hi.x, v.x), std::max(hi.y, v.y)};
  return std::max(hi.x - lo.x, hi.y - lo.y);
}

std::string fmt(int d, double v) {
  char b[64];
  std::snprintf(b, sizeof b, "%.*f", d, v);
  return b;
}

std::size_t count_of(const DxfLayer& l, std::initializer_list<const char*> types) {
  std::size_t n = 0;
  for (const char* t : types) {
    const auto it = l.entities.find(t);
    if (it != l.entities.end()) n += it->second;
  }
  return n;
}

}  // namespace

std::vector<DxfLayerGuess> guess_dxf_layers(const DxfDrawing& d) {
  // The drawing's extent: what a wall layer spans.
  double span = 0;
  {
    Vec2 lo{1e300, 1e300}, hi{-1e300, -1e300};
    for (const auto& [n, l] : d.layers)
      if (l.has_extent())
        lo = {std::min(lo.x, l.min.x), std::min(lo.y, l.min.y)},
        hi = {std::max(hi.x, l.max.x), std::max(hi.y, l.max.y)};
    span = std::max(hi.x - lo.x, hi.y - lo.y);
  }
  std::map<std::string, std::vector<const DxfPath*>> by_layer;
  for (const DxfPath& p : d.paths) by_layer[p.layer].push_back(&p);
  std::vector<DxfLayerGuess> out;
  for (const auto& [name, l] : d.layers) {
    DxfLayerGuess g{name, "", ""};
    const auto& paths = by_layer[name];
    const std::size_t n = l.entity_count();
    const std::size_t text = count_of(l, {"TEXT", "MTEXT", "ATTRIB", "ARCALIGNEDTEXT"});
    const std::size_t dims = count_of(l, {"DIMENSION", "LEADER"});
    const std::size_t hatch = count_of(l, {"HATCH", "SOLID"});
    const std::size_t arcs = count_of(l, {"ARC"});
    if (l.off || l.frozen) {
      g.guess = "hidden";
      g.why = l.frozen ? "frozen in the drawing" : "off in the drawing";
    } else if (n == 0) {
      g.guess = "empty";
      g.why = "no entities";
    } else if (paths.empty() || 2 * (text + dims + hatch) > n) {
      g.guess = text >= dims && text >= hatch ? "text" : dims >= hatch ? "dimensions" : "hatching";
      g.why = core::str_cat(text, " texts, ", dims, " dimensions, ", hatch, " hatches of ", n,
                            " entities");
    } else {
      std::size_t closed = 0;
      std::vector<double> thick, size;
      for (const DxfPath* p : paths) {
        size.push_back(extent(p->points));
        if (!p->closed) continue;
        ++closed;
        const double per = perimeter(p->points, true);
        if (per > 0) thick.push_back(2 * area_of(p->points) / per);
      }
      const double layer_span = l.has_extent() ? std::max(l.max.x - l.min.x, l.max.y - l.min.y) : 0;
      const double t = median(thick), s = median(size);
      const bool wide = span > 0 && layer_span >= 0.6 * span;
      if (arcs > 0 && arcs * 4 >= paths.size() && closed * 2 < paths.size() && s < 2.5) {
        g.guess = "doors";
        g.why = core::str_cat(arcs, " arcs among ", paths.size(), " open curves under ", fmt(1, s),
                              " m: swing arcs and leaves");
      } else if (closed * 5 >= paths.size() * 4 && wide && t < 0.6) {
        g.guess = "walls";
        g.why = core::str_cat(closed, " closed outlines ", fmt(2, t),
                              " m thick (median 2 area / perimeter) across the drawing");
      } else if (closed * 5 >= paths.size() * 4 && wide && t >= 0.6) {
        g.guess = "rooms";
        g.why = core::str_cat(closed, " closed outlines ", fmt(1, t),
                              " m thick: areas, a zone layer (--free-layers)");
      } else if (closed * 2 >= paths.size() && s < 3.0) {
        g.guess = "furniture";
        g.why = core::str_cat(paths.size(), " small shapes, median ", fmt(2, s), " m across");
      } else if (wide) {
        g.guess = "walls (pieces)";
        g.why = core::str_cat(paths.size() - closed, " open curves across the drawing: walls ",
                              "drawn as lines, if their ends meet");
      } else {
        g.guess = "other";
        g.why = core::str_cat(paths.size(), " curves, ", closed, " closed, median ", fmt(2, s),
                              " m across");
      }
    }
    out.push_back(std::move(g));
  }
  return out;
}

std::string run_dxf_layers_job(const std::filesystem::path& dxf, std::optional<double> unit_m,
                               const std::optional<std::filesystem::path>& out_dir) {
  if (out_dir) core::refuse_output_over_input(*out_dir / "layers.png", "--out", {dxf});
  DxfReadOptions o;
  o.unit_m = unit_m;
  o.tolerance_m = 0.02;  // a picture and a guess: coarse chords are enough
  const DxfDrawing d = read_dxf(dxf, o);
  const std::vector<DxfLayerGuess> guesses = guess_dxf_layers(d);
  std::string s = core::str_cat(dxf.filename().string(), ": ", d.layers.size(), " layers, ",
                                d.entities, " entities, units ", d.units, "\n");
  for (const DxfLayerGuess& g : guesses) {
    const DxfLayer& l = d.layers.at(g.layer);
    std::string types;
    for (const auto& [t, k] : l.entities)
      types += core::str_cat(types.empty() ? "" : " ", t, ":", k);
    s += core::str_cat("  ", g.layer, ": ", l.entity_count(), " entities (",
                       types.empty() ? "none" : types, ")");
    if (l.has_extent())
      s += core::str_cat(", extent (", fmt(2, l.min.x), ", ", fmt(2, l.min.y), ") - (",
                         fmt(2, l.max.x), ", ", fmt(2, l.max.y), ") m");
    s += core::str_cat(", guess: ", g.guess, " (", g.why, ")\n");
  }
  std::vector<std::string> walls;
  for (const DxfLayerGuess& g : guesses)
    if (g.guess == "walls" || g.guess == "walls (pieces)") walls.push_back(g.layer);
  if (!walls.empty()) {
    std::string w;
    for (const auto& x : walls) w += core::str_cat(w.empty() ? "" : ",", x);
    s += core::str_cat("  try: map-tools grid --dxf ", dxf.string(), " --layers ", w,
                       " --res 5cm --out DIR\n");
  }
  if (out_dir) {
    // One panel per layer that draws curves, every panel at the drawing's scale, so the layers
    // can be told apart and laid over each other by eye.
    std::vector<const DxfLayerGuess*> shown;
    for (const DxfLayerGuess& g : guesses)
      if (d.layers.at(g.layer).paths > 0) shown.push_back(&g);
    if (shown.empty()) core::fail(dxf.string(), ": no layer draws a curve: no contact sheet");
    Vec2 lo{1e300, 1e300}, hi{-1e300, -1e300};
    for (const auto* g : shown) {
      const DxfLayer& l = d.layers.at(g->layer);
      lo = {std::min(lo.x, l.min.x), std::min(lo.y, l.min.y)};
      hi = {std::max(hi.x, l.max.x), std::max(hi.y, l.max.y)};
    }
    const int panel = 360, label = 24, cols = std::min<int>(4, int(shown.size()));
    const int rows = int((shown.size() + std::size_t(cols) - 1) / std::size_t(cols));
    const double size = std::max({hi.x - lo.x, hi.y - lo.y, 1e-6});
    const double ppm = (panel - 20) / size;
    picture::Canvas c(cols * panel, rows * (panel + label), picture::kWhite);
    std::map<std::string, std::size_t> slot;
    for (std::size_t i = 0; i < shown.size(); ++i) slot[shown[i]->layer] = i;
    const auto origin = [&](std::size_t i) {
      return std::pair{int(i % std::size_t(cols)) * panel,
                       int(i / std::size_t(cols)) * (panel + label)};
    };
    for (std::size_t i = 0; i < shown.size(); ++i) {
      const auto [x0, y0] = origin(i);
      c.rect(x0, y0, x0 + panel - 1, y0 + label - 2, picture::kLightGrey);
      std::string text = core::str_cat(shown[i]->layer, ": ", shown[i]->guess);
      for (char& ch : text)
        if (!picture::has_glyph(ch)) ch = '_';
      while (text.size() > 1 && picture::text_width(text, 2) > panel - 8) text.pop_back();
      picture::draw_text(c, x0 + 4, y0 + 5, text, picture::kBlack, 2);
      c.rect(x0, y0 + label - 1, x0 + panel - 1, y0 + label - 1, picture::kGrey);
      c.rect(x0 + panel - 1, y0, x0 + panel - 1, y0 + label + panel - 1, picture::kGrey);
    }
    for (const DxfPath& p : d.paths) {
      const auto it = slot.find(p.layer);
      if (it == slot.end()) continue;
      const auto [x0, y0] = origin(it->second);
      const auto px = [&](Vec2 v) {
        return std::pair{x0 + 10 + (v.x - lo.x) * ppm,
                         y0 + label + panel - 10 - (v.y - lo.y) * ppm};
      };
      const std::size_t n = p.points.size();
      for (std::size_t k = 0; k + 1 < n + (p.closed ? 1 : 0); ++k) {
        const auto [ax, ay] = px(p.points[k]);
        const auto [bx, by] = px(p.points[(k + 1) % n]);
        c.line(ax, ay, bx, by, picture::kBlack);
      }
    }
    std::error_code ec;
    std::filesystem::create_directories(*out_dir, ec);
    if (ec) core::fail(out_dir->string(), ": cannot create the output directory: ", ec.message());
    picture::write_png(c, *out_dir / "layers.png");
    s += core::str_cat("  contact sheet: ", (*out_dir / "layers.png").string(), "\n");
  }
  return s;
}

}  // namespace floorcast::maptools

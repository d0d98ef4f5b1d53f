// floorcast plan --floors DIR --building data/building.yaml --from M:x,y --to N:x,y
//                --out route.csv [--png route.png]
// Thin: parses, calls floorcast::nav, writes route.csv (and the picture), prints the length,
// the modules and the planning time. docs/navigation.md#floorcast-plan.
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <string>

#include "commands.hpp"
#include "floorcast/core/atomic_file.hpp"
#include "floorcast/core/error.hpp"
#include "floorcast/core/file_io.hpp"
#include "floorcast/core/parse.hpp"
#include "floorcast/core/units.hpp"
#include "floorcast/manifest/building.hpp"
#include "floorcast/nav/route.hpp"
#include "floorcast/picture/picture.hpp"

namespace fc = floorcast;
namespace pic = floorcast::picture;

namespace {

fc::nav::ModulePoint parse_module_point(const std::string& text, const char* what) {
  const auto colon = text.find(':');
  if (colon == std::string::npos || colon == 0)
    fc::core::fail(what, ": '", text, "': expected MODULE:x,y (e.g. 3:12.5,4.0)");
  const auto id =
      fc::core::parse_number_list(std::string_view(text).substr(0, colon), what, 1, 1)[0];
  if (id != double(int(id)) || id < 0)
    fc::core::fail(what, ": '", text, "': the module is not an id");
  return {int(id), fc::core::parse_point(std::string_view(text).substr(colon + 1), what)};
}

// One panel per leg, side by side: the module's mesh (free space light green), its portals
// (doors blue, lifts red), the leg's path, its start and end.
void draw_route(const fc::nav::RouteGraph& graph, const fc::nav::Route& route,
                const fc::manifest::Building& building, const std::string& png) {
  constexpr int kPanel = 640, kGap = 8;
  struct Panel {
    const fc::nav::RouteLeg* leg;
    fc::core::Vec2 lo, hi;
    double ppm;
    int w, h;
  };
  std::vector<Panel> panels;
  int width = kGap, height = 0;
  for (const auto& leg : route.legs) {
    const auto& mesh = graph.planner(leg.module).mesh();
    fc::core::Vec2 lo{1e300, 1e300}, hi{-1e300, -1e300};
    for (const auto& poly : mesh.free_space)
      for (const auto p : poly.outer) {
        lo = {std::min(lo.x, p.x), std::min(lo.y, p.y)};
        hi = {std::max(hi.x, p.x), std::max(hi.y, p.y)};
      }
    if (!(hi.x > lo.x))
      fc::core::fail("plan --png: module ", leg.module, " has no free space drawn");
    lo = lo - fc::core::Vec2{0.5, 0.5};
    hi = hi + fc::core::Vec2{0.5, 0.5};
    const double ppm = pic::MapCanvas::fit_scale(hi - lo, kPanel);
    const int w = int((hi.x - lo.x) * ppm) + 1, h = int((hi.y - lo.y) * ppm) + 1;
    panels.push_back({&leg, lo, hi, ppm, w, h});
    width += w + kGap;
    height = std::max(height, h);
  }
  pic::Canvas canvas(width, height + 2 * kGap, pic::kWhite);
  int x0 = kGap;
  for (const auto& p : panels) {
    const auto& planner = graph.planner(p.leg->module);
    // Pixel by pixel: free (on the mesh) or not; the panel's own frame of map metres.
    for (int y = 0; y < p.h; ++y)
      for (int x = 0; x < p.w; ++x) {
        const fc::core::Vec2 m{p.lo.x + (x + 0.5) / p.ppm, p.lo.y + (p.h - y - 0.5) / p.ppm};
        canvas.set(x0 + x, kGap + y,
                   planner.triangle_at(m) >= 0 ? pic::Rgb{205, 240, 205} : pic::kLightGrey);
      }
    // MapCanvas counts y up from the canvas's bottom edge: the panel's lower-left corner
    // p.lo sits at pixel (x0, kGap + h).
    const fc::core::Vec2 origin{p.lo.x - x0 / p.ppm,
                                p.lo.y - (canvas.height() - kGap - p.h) / p.ppm};
    pic::MapCanvas map(canvas, origin, p.ppm);
    const auto& mesh = planner.mesh();
    for (const auto& poly : mesh.free_space) {
      auto ring = [&](const fc::artifacts::Ring& r) {
        for (std::size_t i = 0; i < r.size(); ++i)
          map.line(r[i], r[(i + 1) % r.size()], pic::kGrey);
      };
      ring(poly.outer);
      for (const auto& h : poly.holes) ring(h);
    }
    for (const auto& portal : building.portals_of(p.leg->module))
      map.line(portal.a, portal.b,
               portal.kind == fc::artifacts::PortalKind::Lift ? pic::kRed : pic::kBlue, 3);
    const auto& pts = p.leg->points;
    for (std::size_t i = 0; i + 1 < pts.size(); ++i) map.line(pts[i], pts[i + 1], pic::kPurple, 2);
    for (const auto q : pts) map.disc(q, 2.0, pic::kPurple);
    map.disc(pts.front(), 5.0, pic::kGreen);
    map.disc(pts.back(), 5.0, pic::kOrange);
    x0 += p.w + kGap;
  }
  pic::write_png(canvas, png);
}

}  // namespace

void floorcast::app::add_plan_command(CLI::App& app) {
  struct Options {
    std::string floors, building, from, to, out, png;
    fc::nav::RouteOptions route;
    std::string snap_tolerance = fc::core::str_cat(fc::nav::RouteOptions{}.snap_tolerance_m, "m");
  };
  auto o = std::make_shared<Options>();
  auto* cmd = app.add_subcommand("plan", "plan a route across the building's modules to route.csv");
  cmd->add_option("--floors", o->floors, "the modules' artifacts (build/floors or a bundle)")
      ->required();
  cmd->add_option("--building", o->building, "the building manifest (data/building.yaml)")
      ->required();
  cmd->add_option("--from", o->from, "start, MODULE:x,y (metres, that module's frame)")->required();
  cmd->add_option("--to", o->to, "goal, MODULE:x,y")->required();
  cmd->add_option("--out", o->out, "route.csv to write")->required();
  cmd->add_option("--png", o->png, "picture of the route (one panel per module visited)");
  cmd->add_option("--snap-tolerance", o->snap_tolerance,
                  "start/goal this far off the mesh are moved onto it (m unless suffixed)")
      ->capture_default_str();
  cmd->add_option("--lift-wait", o->route.lift_wait_s, "waiting time at a lift (s)")
      ->capture_default_str();
  cmd->callback([o] {
    try {
      o->route.snap_tolerance_m = fc::core::parse_length_m(o->snap_tolerance, "--snap-tolerance");
      const auto from = parse_module_point(o->from, "--from");
      const auto to = parse_module_point(o->to, "--to");
      const auto building = fc::manifest::load_building(o->building);
      // Outputs never replace the building manifest (the floors' artifacts are *.h5, named by
      // the loader, and are guarded by their own writers).
      fc::core::refuse_output_over_input(o->out, "--out", {o->building});
      if (!o->png.empty()) fc::core::refuse_output_over_input(o->png, "--png", {o->building});
      const auto t0 = std::chrono::steady_clock::now();
      const auto graph = fc::nav::RouteGraph::load(o->floors, building, o->route);
      const auto t1 = std::chrono::steady_clock::now();
      const auto route = graph.plan(from, to);
      const auto t2 = std::chrono::steady_clock::now();
      fc::core::write_file_atomically(o->out, fc::nav::route_csv(route));
      if (!o->png.empty()) draw_route(graph, route, building, o->png);
      std::string modules;
      for (std::size_t i = 0; i < route.legs.size(); ++i) {
        if (i) {
          const auto& h = route.handovers[i - 1];
          modules += h.kind == fc::artifacts::PortalKind::Lift
                         ? " =(" + h.portal_id + ", floor " + std::to_string(h.to_floor) + ")=> "
                         : " -(" + h.portal_id + ")-> ";
        }
        modules += std::to_string(route.legs[i].module);
      }
      using ms = std::chrono::duration<double, std::milli>;
      std::printf("route: %.2f m, %zu modules: %s\n", route.length_m, route.legs.size(),
                  modules.c_str());
      std::printf("planning: %.3f ms (graph load %.1f ms); cost %.1f s at %.2f m/s -> %s\n",
                  ms(t2 - t1).count(), ms(t1 - t0).count(), route.cost_s,
                  o->route.nominal_speed_mps, o->out.c_str());
    } catch (const std::exception& e) {
      std::fprintf(stderr, "floorcast: %s\n", e.what());
      throw CLI::RuntimeError(1);
    }
  });
}

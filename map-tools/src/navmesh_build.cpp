#include "floorcast/maptools/navmesh_build.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "cgal_ops.hpp"
#include "floorcast/core/error.hpp"
#include "floorcast/maptools/bounds.hpp"

namespace floorcast::maptools {
namespace {

std::string fmt_m(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.2f", v);
  return buf;
}

// Crossing-number test (Jordan curve); points on the boundary may go either way.
bool in_ring(const artifacts::Ring& r, core::Vec2 q) {
  bool in = false;
  for (std::size_t i = 0, j = r.size() - 1; i < r.size(); j = i++) {
    const core::Vec2 a = r[i], b = r[j];
    if ((a.y > q.y) != (b.y > q.y) && q.x < (b.x - a.x) * (q.y - a.y) / (b.y - a.y) + a.x) in = !in;
  }
  return in;
}

core::Vec2 centroid(const artifacts::Ring& r) {
  core::Vec2 c;
  for (const core::Vec2& v : r) c = c + v;
  return (1.0 / double(r.size())) * c;
}

// Forward: the rasteriser below, shared with compare_free_space.
cv::Mat rasterize(const core::GridGeometry& g,
                  const std::vector<artifacts::PolygonWithHoles>& polys);

}  // namespace

WidestPlace widest_place(const std::vector<artifacts::PolygonWithHoles>& free) {
  // The largest inscribed disc, on a raster: the free space drawn on cells of about 1/1000 of
  // its extent (at least 1 mm), the Euclidean distance transform (Felzenszwalb & Huttenlocher
  // 2012, via OpenCV) at every free cell, the farthest cell. Accurate to about one cell: good
  // enough to tell a user how wide a room is, not to decide what is safe.
  double x0 = 1e300, y0 = 1e300, x1 = -1e300, y1 = -1e300;
  for (const artifacts::PolygonWithHoles& p : free)
    for (const core::Vec2& v : p.outer)
      x0 = std::min(x0, v.x), y0 = std::min(y0, v.y), x1 = std::max(x1, v.x),
      y1 = std::max(y1, v.y);
  WidestPlace out;
  if (!(x0 < x1 && y0 < y1)) return out;
  const double cell = std::max(1e-3, std::max(x1 - x0, y1 - y0) / 1000.0);
  const core::GridGeometry g(int(std::ceil((y1 - y0) / cell)) + 2,
                             int(std::ceil((x1 - x0) / cell)) + 2, cell, {x0 - cell, y0 - cell});
  const cv::Mat in = rasterize(g, free);
  cv::Mat dist;
  cv::distanceTransform(in, dist, cv::DIST_L2, cv::DIST_MASK_PRECISE);
  double mx = 0;
  cv::Point at;
  cv::minMaxLoc(dist, nullptr, &mx, nullptr, &at);
  if (mx <= 0) return out;
  out.width_m = 2 * mx * cell;
  out.centre_m = g.cell_center({g.rows() - 1 - at.y, at.x});
  return out;
}

bool contains(const artifacts::PolygonWithHoles& p, core::Vec2 q) {
  if (!in_ring(p.outer, q)) return false;
  for (const artifacts::Ring& h : p.holes)
    if (in_ring(h, q)) return false;
  return true;
}

NavMeshBuild build_navmesh(const std::vector<Polyline>& polylines, const NavMeshOptions& opt,
                           const std::string& source) {
  opt.fit.validate();
  bounds::kErosion.check(opt.erosion_m,
                         "erosion radius (--erode, or robot_radius_m + clearance_m)");
  std::vector<NamedRing> rings;
  rings.reserve(polylines.size());
  std::size_t fitted_vertices = 0, largest_ring = 0;
  for (const Polyline& pl : polylines) {
    rings.push_back(fit_ring(pl, opt.fit, source));
    fitted_vertices += rings.back().ring.size();
    if (rings.back().ring.size() > rings[largest_ring].ring.size()) largest_ring = rings.size() - 1;
  }
  if (opt.boundary) fitted_vertices += opt.boundary->size();
  if (fitted_vertices > bounds::kMaxFittedVertices)
    core::fail(source, ": ", fitted_vertices, " vertices after fitting within the tolerance ",
               opt.fit.tolerance_m, " m (the largest ring, polyline ", rings[largest_ring].id,
               " at line ", rings[largest_ring].line, ", has ", rings[largest_ring].ring.size(),
               "); the exact polygon stage takes at most ", bounds::kMaxFittedVertices,
               " (docs/reliability.md): split the module, or raise --tolerance if the detail "
               "is finer than the robot needs");

  NavMeshBuild out;
  out.ring_count = rings.size();
  std::optional<artifacts::Ring> outline;
  std::vector<artifacts::Ring> obstacles, regions;
  for (const Polyline& pl : opt.regions) regions.push_back(fit_ring(pl, opt.fit, source).ring);
  if (!regions.empty()) {
    out.outline = core::str_cat("union of ", regions.size(), " regions");
    for (NamedRing& r : rings) obstacles.push_back(std::move(r.ring));
  } else if (opt.boundary) {
    Polyline b{"boundary", *opt.boundary, {}, {}};
    outline = fit_ring(b, opt.fit, "boundary").ring;
    out.outline = "boundary";
    for (NamedRing& r : rings) obstacles.push_back(std::move(r.ring));
  } else {
    std::size_t largest = 0;
    for (std::size_t i = 1; i < rings.size(); ++i)
      if (signed_area(rings[i].ring) > signed_area(rings[largest].ring)) largest = i;
    bool encloses = true;
    for (std::size_t i = 0; i < rings.size() && encloses; ++i)
      if (i != largest) encloses = in_ring(rings[largest].ring, centroid(rings[i].ring));
    if (encloses && rings.size() > 0) {
      outline = rings[largest].ring;
      out.outline = "polyline " + rings[largest].id;
    } else {
      out.outline = "enclosed by the rings";
    }
    for (std::size_t i = 0; i < rings.size(); ++i)
      if (!(outline && i == largest)) obstacles.push_back(std::move(rings[i].ring));
  }

  cgal::FreeSpace fs =
      cgal::build_free_space(outline, obstacles, opt.erosion_m, opt.fit.tolerance_m, regions);
  if (!opt.seeds.empty()) {
    // Keep the regions that hold a seed, and the eroded parts inside them.
    std::vector<artifacts::PolygonWithHoles> kept;
    for (const artifacts::PolygonWithHoles& p : fs.drawn)
      if (std::any_of(opt.seeds.begin(), opt.seeds.end(),
                      [&](core::Vec2 s) { return contains(p, s); }))
        kept.push_back(p);
    for (const core::Vec2& s : opt.seeds)
      if (std::none_of(fs.drawn.begin(), fs.drawn.end(),
                       [&](const auto& p) { return contains(p, s); }))
        core::fail(source, ": seed (", s.x, ", ", s.y,
                   ") m lies in no free region of the polygons (inside an "
                   "obstacle or outside the outline)");
    std::vector<artifacts::PolygonWithHoles> eroded;
    for (const artifacts::PolygonWithHoles& e : fs.eroded)
      if (std::any_of(kept.begin(), kept.end(), [&](const auto& p) {
            return contains(p, centroid(e.outer)) || contains(p, e.outer.front());
          }))
        eroded.push_back(e);
    fs.drawn = std::move(kept);
    fs.eroded = std::move(eroded);
  }
  if (fs.drawn.empty())
    core::fail(source, ": the polygons leave no free space (outline: ", out.outline, ")");
  if (fs.eroded.empty()) {
    // A units slip (--erode 20 meant in cm) or a robot wider than the rooms: say how wide the
    // free space is, so the user sees which of the two it was.
    const WidestPlace w = widest_place(fs.drawn);
    core::fail(source, ": erosion radius ", opt.erosion_m,
               " m leaves no free space: the free space is at most about ", fmt_m(w.width_m),
               " m wide (its widest place is at (", fmt_m(w.centre_m.x), ", ", fmt_m(w.centre_m.y),
               ") m), so a robot needs a radius below ", fmt_m(w.width_m / 2),
               " m (the radius is --erode, or robot_radius_m + clearance_m of building.yaml)",
               opt.erosion_m >= 10 ? "; was it given in centimetres?" : "");
  }

  cgal::Triangulation t = cgal::triangulate(fs.eroded);
  artifacts::NavMesh& m = out.mesh;
  m.module = opt.module;
  m.robot_radius_m = opt.erosion_m;
  m.free_space = std::move(fs.drawn);
  m.eroded = std::move(fs.eroded);
  m.vertices = std::move(t.vertices);
  m.triangles = std::move(t.triangles);
  m.adjacency = std::move(t.adjacency);
  m.portals = opt.portals;
  m.validate();
  return out;
}

namespace {

// Polygons onto the grid's cells, exactly: a cell is in when its centre is inside (even-odd
// over every ring), by a scanline through each row of centres. Raster row 0 is the top row.
cv::Mat rasterize(const core::GridGeometry& g,
                  const std::vector<artifacts::PolygonWithHoles>& polys) {
  std::vector<std::pair<core::Vec2, core::Vec2>> edges;
  auto add = [&](const artifacts::Ring& r) {
    for (std::size_t i = 0; i < r.size(); ++i) edges.emplace_back(r[i], r[(i + 1) % r.size()]);
  };
  for (const artifacts::PolygonWithHoles& p : polys) {
    add(p.outer);
    for (const artifacts::Ring& h : p.holes) add(h);
  }
  cv::Mat m(g.rows(), g.cols(), CV_8UC1, cv::Scalar(0));
  std::vector<double> xs;
  for (int r = 0; r < g.rows(); ++r) {
    const double y = g.cell_center({r, 0}).y;
    xs.clear();
    for (const auto& [a, b] : edges)
      if ((a.y > y) != (b.y > y)) xs.push_back(a.x + (y - a.y) * (b.x - a.x) / (b.y - a.y));
    std::sort(xs.begin(), xs.end());
    std::uint8_t* out = m.ptr<std::uint8_t>(g.rows() - 1 - r);
    for (std::size_t k = 0; k + 1 < xs.size(); k += 2) {
      // Cells whose centre x lies in (xs[k], xs[k+1]).
      const double c0 = (xs[k] - g.origin_m().x) / g.resolution_m() - 0.5;
      const double c1 = (xs[k + 1] - g.origin_m().x) / g.resolution_m() - 0.5;
      const int from = std::max(0, int(std::floor(c0)) + 1),
                to = std::min(g.cols() - 1, int(std::ceil(c1)) - 1);
      for (int c = from; c <= to; ++c) out[c] = 255;
    }
  }
  return m;
}

cv::Mat boundary_of(const cv::Mat& region) {
  cv::Mat eroded, b;
  cv::erode(region, eroded, cv::Mat(), {-1, -1}, 1, cv::BORDER_CONSTANT, cv::Scalar(0));
  cv::subtract(region, eroded, b);
  return b;
}

// Largest distance from a pixel of `from` to the nearest pixel of `to` (pixels).
double directed_hausdorff(const cv::Mat& from, const cv::Mat& to) {
  if (cv::countNonZero(to) == 0 || cv::countNonZero(from) == 0) return 0;
  cv::Mat inv, dist;
  cv::bitwise_not(to, inv);
  cv::distanceTransform(inv, dist, cv::DIST_L2, cv::DIST_MASK_PRECISE);
  double mx = 0;
  cv::minMaxLoc(dist, nullptr, &mx, nullptr, nullptr, from);
  return mx;
}

}  // namespace

Agreement compare_free_space(const artifacts::OccupancyGrid& grid,
                             const std::vector<artifacts::PolygonWithHoles>& free) {
  const core::GridGeometry& g = grid.geometry();
  cv::Mat a(g.rows(), g.cols(), CV_8UC1);
  for (int r = 0; r < g.rows(); ++r)
    for (int c = 0; c < g.cols(); ++c)
      a.at<std::uint8_t>(g.rows() - 1 - r, c) = grid.at({r, c}) == artifacts::Cell::Free ? 255 : 0;
  const cv::Mat b = rasterize(g, free);
  cv::Mat both, either;
  cv::bitwise_and(a, b, both);
  cv::bitwise_or(a, b, either);
  Agreement out;
  out.grid_free = std::size_t(cv::countNonZero(a));
  out.polygon_free = std::size_t(cv::countNonZero(b));
  out.both = std::size_t(cv::countNonZero(both));
  const int n_either = cv::countNonZero(either);
  out.iou = n_either ? double(out.both) / n_either : 1.0;
  const cv::Mat ba = boundary_of(a), bb = boundary_of(b);
  out.largest_offset_m =
      std::max(directed_hausdorff(ba, bb), directed_hausdorff(bb, ba)) * g.resolution_m();
  return out;
}

std::string render_navmesh_preview(const artifacts::NavMesh& mesh,
                                   const artifacts::OccupancyGrid* grid) {
  double x0 = 1e300, y0 = 1e300, x1 = -1e300, y1 = -1e300;
  auto extend = [&](core::Vec2 v) {
    x0 = std::min(x0, v.x), y0 = std::min(y0, v.y), x1 = std::max(x1, v.x), y1 = std::max(y1, v.y);
  };
  for (const auto& p : mesh.free_space)
    for (const core::Vec2& v : p.outer) extend(v);
  if (grid) {
    extend(grid->geometry().origin_m());
    extend(grid->geometry().origin_m() +
           core::Vec2{grid->geometry().width_m(), grid->geometry().height_m()});
  }
  if (x0 > x1) x0 = y0 = 0, x1 = y1 = 1;
  const double margin = 0.25;
  x0 -= margin, y0 -= margin, x1 += margin, y1 += margin;
  const double scale = 1600.0 / std::max(x1 - x0, y1 - y0);  // pixels per metre
  const int w = std::max(1, int((x1 - x0) * scale)), h = std::max(1, int((y1 - y0) * scale));
  cv::Mat img(h, w, CV_8UC3, cv::Scalar(255, 255, 255));
  auto px = [&](core::Vec2 v) {
    return cv::Point(int((v.x - x0) * scale), int((y1 - v.y) * scale));
  };
  if (grid) {
    const core::GridGeometry& g = grid->geometry();
    for (int r = 0; r < g.rows(); ++r)
      for (int c = 0; c < g.cols(); ++c) {
        if (grid->at({r, c}) == artifacts::Cell::Free) continue;
        const core::Vec2 lo = g.cell_lower_left({r, c});
        cv::rectangle(img, px(lo), px(lo + core::Vec2{g.resolution_m(), g.resolution_m()}),
                      grid->at({r, c}) == artifacts::Cell::Occupied ? cv::Scalar(120, 120, 120)
                                                                    : cv::Scalar(190, 170, 170),
                      cv::FILLED);
      }
  }
  auto contour = [&](const artifacts::Ring& r) {
    std::vector<cv::Point> c;
    for (const core::Vec2& v : r) c.push_back(px(v));
    return c;
  };
  std::vector<std::vector<cv::Point>> eroded;
  for (const auto& p : mesh.eroded) {
    eroded.push_back(contour(p.outer));
    for (const artifacts::Ring& hole : p.holes) eroded.push_back(contour(hole));
  }
  if (!eroded.empty()) {
    cv::Mat layer = img.clone();
    cv::fillPoly(layer, eroded, cv::Scalar(170, 235, 170));
    cv::addWeighted(layer, 0.6, img, 0.4, 0, img);
  }
  for (const auto& t : mesh.triangles) {
    const std::vector<cv::Point> tri{px(mesh.vertices[std::size_t(t[0])]),
                                     px(mesh.vertices[std::size_t(t[1])]),
                                     px(mesh.vertices[std::size_t(t[2])])};
    cv::polylines(img, tri, true, cv::Scalar(40, 120, 40), 1, cv::LINE_AA);
  }
  for (const auto& p : mesh.free_space) {
    cv::polylines(img, contour(p.outer), true, cv::Scalar(200, 60, 0), 2, cv::LINE_AA);
    for (const artifacts::Ring& hole : p.holes)
      cv::polylines(img, contour(hole), true, cv::Scalar(200, 60, 0), 2, cv::LINE_AA);
  }
  for (const artifacts::Portal& p : mesh.portals)
    cv::line(img, px(p.a), px(p.b), cv::Scalar(0, 0, 230), 4);
  std::vector<std::uint8_t> buf;
  if (!cv::imencode(".png", img, buf)) core::fail("navmesh preview: PNG encoding failed");
  return std::string(buf.begin(), buf.end());
}

}  // namespace floorcast::maptools

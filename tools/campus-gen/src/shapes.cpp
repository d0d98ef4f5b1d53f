#include "shapes.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "floorcast/core/error.hpp"

namespace floorcast::campus {

std::vector<core::Vec2> arc_points(core::Vec2 a, core::Vec2 b, double bulge, double max_step) {
  if (bulge == 0.0) return {b};
  // DXF bulge: theta = 4 atan(bulge) is the included angle (positive = counter-clockwise), the
  // sagitta is bulge * chord / 2, and the centre lies on the chord's perpendicular bisector.
  const core::Vec2 d = b - a;
  const double c = norm(d);
  if (c == 0.0) core::fail("arc_points: zero-length arc");
  const double theta = 4.0 * std::atan(bulge);
  const double r = c / (2.0 * std::sin(theta / 2.0));  // signed, like theta
  const double s = bulge * c / 2.0;
  const core::Vec2 left{-d.y / c, d.x / c};
  const core::Vec2 mid = 0.5 * (a + b);
  const core::Vec2 centre = mid + (r - s) * left;
  const double a0 = std::atan2(a.y - centre.y, a.x - centre.x);
  const double radius = std::abs(r);
  const int n = std::max(1, int(std::ceil(std::abs(theta) * radius / max_step)));
  std::vector<core::Vec2> out;
  out.reserve(std::size_t(n));
  for (int i = 1; i < n; ++i) {
    const double t = a0 + theta * double(i) / double(n);
    out.push_back({centre.x + radius * std::cos(t), centre.y + radius * std::sin(t)});
  }
  out.push_back(b);  // exactly b, not a rounded copy
  return out;
}

Polyline flatten(const BulgeRing& ring, double max_step) {
  Polyline out;
  if (ring.empty()) return out;
  out.push_back(ring.front().p);
  for (std::size_t i = 0; i < ring.size(); ++i) {
    const Vertex& v = ring[i];
    const core::Vec2 next = ring[(i + 1) % ring.size()].p;
    for (core::Vec2 p : arc_points(v.p, next, v.bulge, max_step)) out.push_back(p);
  }
  return out;
}

double signed_area(const Polyline& ring) {
  double a = 0.0;
  for (std::size_t i = 0; i < ring.size(); ++i) a += cross(ring[i], ring[(i + 1) % ring.size()]);
  return a / 2.0;
}

BulgeRing circle(core::Vec2 centre, double radius) {
  const double b = std::tan(std::numbers::pi / 8.0);  // quarter arc: theta = 90 degrees
  return {{{centre.x + radius, centre.y}, b},
          {{centre.x, centre.y + radius}, b},
          {{centre.x - radius, centre.y}, b},
          {{centre.x, centre.y - radius}, b}};
}

BulgeRing arc_band(core::Vec2 centre, double r_in, double r_out, double a0, double a1) {
  if (!(a1 > a0) || !(r_out > r_in) || !(r_in > 0)) core::fail("arc_band: bad parameters");
  const int pieces = int(std::ceil((a1 - a0) / std::numbers::pi - 1e-9));
  const double step = (a1 - a0) / pieces;
  const double b = std::tan(step / 4.0);
  auto at = [&](double r, double t) {
    return core::Vec2{centre.x + r * std::cos(t), centre.y + r * std::sin(t)};
  };
  BulgeRing ring;
  // Outer arc counter-clockwise, straight end, inner arc back clockwise, straight end: the band
  // lies on the left, so the ring runs counter-clockwise.
  for (int i = 0; i < pieces; ++i) ring.push_back({at(r_out, a0 + i * step), b});
  ring.push_back({at(r_out, a1), 0.0});
  for (int i = 0; i < pieces; ++i) ring.push_back({at(r_in, a1 - i * step), -b});
  ring.push_back({at(r_in, a0), 0.0});
  return ring;
}

namespace {

std::vector<double> lattice(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  v.erase(
      std::unique(v.begin(), v.end(), [](double a, double b) { return std::abs(a - b) < 1e-9; }),
      v.end());
  return v;
}

}  // namespace

RectilinearPlan::RectilinearPlan(Rect outline, const std::vector<Rect>& walls)
    : outline_(outline), walls_(walls) {
  std::vector<double> xs{outline.x0, outline.x1}, ys{outline.y0, outline.y1};
  for (const Rect& r : walls) {
    if (!(r.x1 > r.x0 && r.y1 > r.y0))
      core::fail("wall rectangle with no area at ", r.x0, ",", r.y0);
    xs.push_back(std::clamp(r.x0, outline.x0, outline.x1));
    xs.push_back(std::clamp(r.x1, outline.x0, outline.x1));
    ys.push_back(std::clamp(r.y0, outline.y0, outline.y1));
    ys.push_back(std::clamp(r.y1, outline.y0, outline.y1));
  }
  xs_ = lattice(xs);
  ys_ = lattice(ys);
  const std::size_t nx = xs_.size() - 1, ny = ys_.size() - 1;
  free_.assign(nx * ny, 1);
  wall_.assign(nx * ny, 0);
  for (std::size_t j = 0; j < ny; ++j) {
    const double cy = 0.5 * (ys_[j] + ys_[j + 1]);
    for (std::size_t i = 0; i < nx; ++i) {
      const double cx = 0.5 * (xs_[i] + xs_[i + 1]);
      for (const Rect& r : walls) {
        if (cx > r.x0 && cx < r.x1 && cy > r.y0 && cy < r.y1) {
          wall_[j * nx + i] = 1;
          free_[j * nx + i] = 0;
          break;
        }
      }
    }
  }
}

std::vector<Polyline> RectilinearPlan::trace(const std::vector<std::uint8_t>& mask,
                                             bool strict) const {
  const int nx = int(xs_.size()) - 1, ny = int(ys_.size()) - 1;
  const int stride = nx + 1;
  auto node = [&](int i, int j) { return j * stride + i; };
  auto in = [&](int i, int j) {
    return i >= 0 && j >= 0 && i < nx && j < ny && mask[std::size_t(j * nx + i)] != 0;
  };
  // Directed boundary edges with the masked cell on the left.
  std::vector<std::vector<int>> out(std::size_t(stride * (ny + 1)));
  for (int j = 0; j < ny; ++j) {
    for (int i = 0; i < nx; ++i) {
      if (!in(i, j)) continue;
      if (!in(i, j - 1)) out[std::size_t(node(i, j))].push_back(node(i + 1, j));
      if (!in(i + 1, j)) out[std::size_t(node(i + 1, j))].push_back(node(i + 1, j + 1));
      if (!in(i, j + 1)) out[std::size_t(node(i + 1, j + 1))].push_back(node(i, j + 1));
      if (!in(i - 1, j)) out[std::size_t(node(i, j + 1))].push_back(node(i, j));
    }
  }
  auto pos = [&](int n) {
    return core::Vec2{xs_[std::size_t(n % stride)], ys_[std::size_t(n / stride)]};
  };
  std::vector<Polyline> rings;
  for (int start = 0; start < int(out.size()); ++start) {
    while (!out[std::size_t(start)].empty()) {
      std::vector<int> nodes{start};
      int cur = start;
      do {
        auto& o = out[std::size_t(cur)];
        if (o.size() > 1 && strict) {
          const core::Vec2 p = pos(cur);
          core::fail("campus-gen: two boundaries touch at (", p.x, ", ", p.y, ")");
        }
        const int next = o.back();
        o.pop_back();
        cur = next;
        nodes.push_back(cur);
      } while (cur != start);
      nodes.pop_back();
      // Drop the vertices between collinear edges.
      Polyline ring;
      const std::size_t n = nodes.size();
      for (std::size_t k = 0; k < n; ++k) {
        const core::Vec2 a = pos(nodes[(k + n - 1) % n]), b = pos(nodes[k]),
                         c = pos(nodes[(k + 1) % n]);
        if (std::abs(cross(b - a, c - b)) > 1e-12) ring.push_back(b);
      }
      rings.push_back(std::move(ring));
    }
  }
  return rings;
}

std::vector<Polyline> RectilinearPlan::free_rings() const { return trace(free_, true); }
std::vector<Polyline> RectilinearPlan::wall_rings() const { return trace(wall_, false); }

int RectilinearPlan::free_components() const {
  const int nx = int(xs_.size()) - 1, ny = int(ys_.size()) - 1;
  std::vector<int> label(free_.size(), -1);
  int count = 0;
  for (int s = 0; s < int(free_.size()); ++s) {
    if (!free_[std::size_t(s)] || label[std::size_t(s)] >= 0) continue;
    std::vector<int> stack{s};
    label[std::size_t(s)] = count;
    while (!stack.empty()) {
      const int c = stack.back();
      stack.pop_back();
      const int i = c % nx, j = c / nx;
      const int nb[4][2] = {{i - 1, j}, {i + 1, j}, {i, j - 1}, {i, j + 1}};
      for (const auto& q : nb) {
        if (q[0] < 0 || q[1] < 0 || q[0] >= nx || q[1] >= ny) continue;
        const int k = q[1] * nx + q[0];
        if (free_[std::size_t(k)] && label[std::size_t(k)] < 0) {
          label[std::size_t(k)] = count;
          stack.push_back(k);
        }
      }
    }
    ++count;
  }
  return count;
}

bool RectilinearPlan::is_free(core::Vec2 p, double margin) const {
  if (p.x - margin < outline_.x0 || p.x + margin > outline_.x1 || p.y - margin < outline_.y0 ||
      p.y + margin > outline_.y1)
    return false;
  for (const Rect& r : walls_) {
    if (p.x + margin > r.x0 && p.x - margin < r.x1 && p.y + margin > r.y0 && p.y - margin < r.y1)
      return false;
  }
  return true;
}

}  // namespace floorcast::campus

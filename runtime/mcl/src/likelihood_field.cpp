#include "floorcast/mcl/likelihood_field.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

namespace floorcast::mcl {
namespace {

// 1D squared distance transform of f (Felzenszwalb & Huttenlocher, "Distance Transforms of
// Sampled Functions", 2012, Algorithm 1): lower envelope of parabolas.
void dt_1d(const float* f, int n, int stride, float* out, int out_stride, std::vector<int>& v,
           std::vector<float>& z, std::vector<float>& buf) {
  for (int q = 0; q < n; ++q) buf[std::size_t(q)] = f[std::size_t(q) * stride];
  int k = 0;
  v[0] = 0;
  z[0] = -std::numeric_limits<float>::infinity();
  z[1] = std::numeric_limits<float>::infinity();
  auto intersect = [&](int q, int p) {
    return ((buf[std::size_t(q)] + float(q) * float(q)) -
            (buf[std::size_t(p)] + float(p) * float(p))) /
           (2.0f * float(q - p));
  };
  for (int q = 1; q < n; ++q) {
    // z[0] = -inf, so k never drops below 0 (every s here is finite).
    float s = intersect(q, v[std::size_t(k)]);
    while (s <= z[std::size_t(k)]) {
      --k;
      s = intersect(q, v[std::size_t(k)]);
    }
    ++k;
    v[std::size_t(k)] = q;
    z[std::size_t(k)] = s;
    z[std::size_t(k) + 1] = std::numeric_limits<float>::infinity();
  }
  k = 0;
  for (int q = 0; q < n; ++q) {
    while (z[std::size_t(k) + 1] < float(q)) ++k;
    const int p = v[std::size_t(k)];
    out[std::size_t(q) * out_stride] = float(q - p) * float(q - p) + buf[std::size_t(p)];
  }
}

}  // namespace

std::vector<float> distance_transform(int rows, int cols,
                                      const std::vector<std::uint8_t>& obstacle) {
  // "Infinity" that stays finite in the arithmetic above: beyond any squared distance here.
  const float big = 4.0f * (float(rows) * float(rows) + float(cols) * float(cols)) + 1.0f;
  std::vector<float> f(obstacle.size()), g(obstacle.size());
  for (std::size_t i = 0; i < obstacle.size(); ++i) f[i] = obstacle[i] ? 0.0f : big;
  const int n = std::max(rows, cols);
  std::vector<int> v(std::size_t(n) + 1);
  std::vector<float> z(std::size_t(n) + 2), buf(std::size_t(n) + 1);
  for (int c = 0; c < cols; ++c) dt_1d(f.data() + c, rows, cols, g.data() + c, cols, v, z, buf);
  for (int r = 0; r < rows; ++r)
    dt_1d(g.data() + std::size_t(r) * cols, cols, 1, f.data() + std::size_t(r) * cols, 1, v, z,
          buf);
  for (auto& x : f) x = x >= big ? std::numeric_limits<float>::max() : std::sqrt(x);
  return f;
}

std::vector<std::uint8_t> obstacles_from_table(const artifacts::RayTableView& t) {
  const core::GridGeometry& g = t.geometry();
  std::vector<std::uint8_t> obstacle(g.cell_count(), 0);
  const double res = g.resolution_m();
  const double step = res / 4.0;
  for (int row = 0; row < g.rows(); ++row)
    for (int col = 0; col < g.cols(); ++col) {
      const core::CellIndex ci{row, col};
      const std::size_t cell = g.linear(ci);
      if (!t.was_cast(cell)) continue;
      // Only cells next to a non-free cell see an obstacle one cell away; every obstacle cell
      // that borders free space is found from its free neighbours.
      bool border = false;
      for (int dr = -1; dr <= 1 && !border; ++dr)
        for (int dc = -1; dc <= 1 && !border; ++dc) {
          const core::CellIndex nb{row + dr, col + dc};
          border = g.contains(nb) && !t.was_cast(g.linear(nb));
        }
      if (!border) continue;
      const core::Vec2 c = g.cell_center(ci);
      for (int k = 0; k < t.angles().count(); ++k) {
        const double r = t.range_m(cell, k);
        if (r >= t.max_range_m() - t.range_scale_m() || r > 2.0 * res) continue;
        const double th = t.angles().angle(k);
        const core::Vec2 dir{std::cos(th), std::sin(th)};
        // The stored range is quantised: walk from just before it to just after it and mark
        // the first cell that is not free.
        for (double s = std::max(0.0, r - t.range_scale_m());
             s <= r + 2.0 * t.range_scale_m() + step; s += step) {
          const core::CellIndex hit = g.cell_of(c + s * dir);
          if (!g.contains(hit)) break;
          const std::size_t h = g.linear(hit);
          if (!t.was_cast(h)) {
            obstacle[h] = 1;
            break;
          }
        }
      }
    }
  return obstacle;
}

LikelihoodField::LikelihoodField(const SensorConfig& c, const artifacts::RayTableView& table)
    : geometry_(table.geometry()) {
  if (!(c.max_range_m > 0))
    core::fail("likelihood field: sensor.max_range_m = ", c.max_range_m,
               ": resolve it against the table first (MclConfig::for_table)");
  const auto obstacle = obstacles_from_table(table);
  auto dist = distance_transform(geometry_.rows(), geometry_.cols(), obstacle);
  const double norm = 1.0 / (c.sigma_hit_m * std::sqrt(2.0 * std::numbers::pi));
  auto score = [&](double d) {
    d = std::min(d, c.field_max_distance_m);
    const double e = d / c.sigma_hit_m;
    return float(std::log(c.z_hit * norm * std::exp(-0.5 * e * e) + c.z_rand / c.max_range_m));
  };
  log_p_.resize(dist.size());
  distance_m_.resize(dist.size());
  for (std::size_t i = 0; i < dist.size(); ++i) {
    const double d = dist[i] == std::numeric_limits<float>::max()
                         ? c.field_max_distance_m
                         : double(dist[i]) * geometry_.resolution_m();
    distance_m_[i] = float(d);
    log_p_[i] = score(d);
  }
  log_p_outside_ = score(c.field_max_distance_m);
}

}  // namespace floorcast::mcl

#include "floorcast/nav/detour.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <queue>

#include "floorcast/core/error.hpp"

namespace floorcast::nav {

void DetourConfig::validate() const {
  auto positive = [](double v, const char* name) {
    if (!(std::isfinite(v) && v > 0))
      core::fail("detour option ", name, " = ", v, ": expected > 0");
  };
  positive(cell_m, "cell_m");
  positive(window_m, "window_m");
  positive(inflate_m, "inflate_m");
  positive(robot_radius_m, "robot_radius_m");
  if (!(std::isfinite(start_free_m) && start_free_m >= 0))
    core::fail("detour option start_free_m = ", start_free_m, ": expected >= 0");
  if (window_m / cell_m > 2000)
    core::fail("detour: window_m / cell_m = ", window_m / cell_m, ": expected <= 2000 cells");
}

std::optional<std::vector<core::Vec2>> plan_detour(const MeshPlanner& planner,
                                                   const core::Pose2& pose, const io::Scan& scan,
                                                   const std::vector<core::Vec2>& path_ahead,
                                                   const DetourConfig& c) {
  c.validate();
  if (path_ahead.empty()) return std::nullopt;
  const int side = 2 * int(std::ceil(c.window_m / c.cell_m)) + 1;
  const core::Vec2 robot = pose.position();
  const core::Vec2 lo{robot.x - 0.5 * side * c.cell_m, robot.y - 0.5 * side * c.cell_m};
  auto cell_of = [&](core::Vec2 p, int& col, int& row) {
    col = int(std::floor((p.x - lo.x) / c.cell_m));
    row = int(std::floor((p.y - lo.y) / c.cell_m));
    return col >= 0 && row >= 0 && col < side && row < side;
  };
  auto centre = [&](int col, int row) {
    return core::Vec2{lo.x + (col + 0.5) * c.cell_m, lo.y + (row + 0.5) * c.cell_m};
  };
  const std::size_t n = std::size_t(side) * std::size_t(side);
  // 0 free, 1 blocked: off the mesh or too near a return.
  std::vector<std::uint8_t> blocked(n, 0);
  for (int row = 0; row < side; ++row)
    for (int col = 0; col < side; ++col)
      blocked[std::size_t(row) * std::size_t(side) + std::size_t(col)] =
          planner.triangle_at(centre(col, row)) < 0;
  // Stamp each return's inflated disc; near the robot only its radius (+1 cm), or the robot
  // standing close to the box would start inside blocked cells.
  const core::Pose2 lidar = pose.compose(c.lidar_mount);
  const int reach = int(std::ceil(c.inflate_m / c.cell_m));
  for (std::size_t i = 0; i < scan.size(); ++i) {
    const double r = scan.range_m[i];
    if (!(r > 0.0) || !std::isfinite(r)) continue;
    const double b = scan.bearing_rad[i];
    const core::Vec2 p = lidar.transform({r * std::cos(b), r * std::sin(b)});
    int pc = 0, pr = 0;
    cell_of(p, pc, pr);
    for (int dr = -reach; dr <= reach; ++dr)
      for (int dc = -reach; dc <= reach; ++dc) {
        const int col = pc + dc, row = pr + dr;
        if (col < 0 || row < 0 || col >= side || row >= side) continue;
        const core::Vec2 q = centre(col, row);
        const double d = norm(q - p);
        const double limit =
            norm(q - robot) < c.start_free_m ? c.robot_radius_m + 0.01 : c.inflate_m;
        if (d < limit) blocked[std::size_t(row) * std::size_t(side) + std::size_t(col)] = 1;
      }
  }
  int sc = 0, sr = 0;
  cell_of(robot, sc, sr);
  const std::size_t start = std::size_t(sr) * std::size_t(side) + std::size_t(sc);
  // The rejoin point: the farthest sample of the path ahead inside the window on a free cell.
  // Samples every cell along the path, stopping where it leaves the window for good.
  int goal_index = -1;
  core::Vec2 goal_point;
  std::size_t goal_segment = 0;
  for (std::size_t i = 0; i + 1 < path_ahead.size() || i == 0; ++i) {
    const core::Vec2 a = path_ahead[i], b = i + 1 < path_ahead.size() ? path_ahead[i + 1] : a;
    const double len = norm(b - a);
    const int steps = std::max(1, int(std::ceil(len / c.cell_m)));
    for (int k = 0; k <= steps; ++k) {
      const core::Vec2 p = a + (double(k) / steps) * (b - a);
      int col = 0, row = 0;
      if (!cell_of(p, col, row)) continue;
      const int idx = row * side + col;
      if (!blocked[std::size_t(idx)] && norm(p - robot) > 2.0 * c.inflate_m) {
        goal_index = idx;
        goal_point = p;
        goal_segment = i;
      }
    }
    if (i + 1 >= path_ahead.size()) break;
  }
  if (goal_index < 0) return std::nullopt;

  // A* over the free cells (the start cell is allowed whatever it holds).
  const double inf = 1e300;
  std::vector<double> g(n, inf);
  std::vector<std::int32_t> parent(n, -1);
  std::vector<std::uint8_t> closed(n, 0);
  const int gc = goal_index % side, gr = goal_index / side;
  auto h = [&](int col, int row) {
    const double dx = std::abs(col - gc), dy = std::abs(row - gr);
    return c.cell_m * (std::max(dx, dy) + (std::sqrt(2.0) - 1.0) * std::min(dx, dy));
  };
  using Item = std::pair<double, std::int32_t>;
  std::priority_queue<Item, std::vector<Item>, std::greater<>> open;
  g[start] = 0.0;
  open.push({h(sc, sr), std::int32_t(start)});
  bool found = false;
  while (!open.empty()) {
    const auto [f, u] = open.top();
    open.pop();
    if (closed[std::size_t(u)]) continue;
    closed[std::size_t(u)] = 1;
    if (u == goal_index) {
      found = true;
      break;
    }
    const int uc = u % side, ur = u / side;
    for (int dr = -1; dr <= 1; ++dr)
      for (int dc = -1; dc <= 1; ++dc) {
        if (!dr && !dc) continue;
        const int col = uc + dc, row = ur + dr;
        if (col < 0 || row < 0 || col >= side || row >= side) continue;
        const std::size_t v = std::size_t(row) * std::size_t(side) + std::size_t(col);
        if (blocked[v] || closed[v]) continue;
        // No corner cutting between two blocked cells.
        if (dr && dc &&
            (blocked[std::size_t(ur) * std::size_t(side) + std::size_t(col)] ||
             blocked[std::size_t(row) * std::size_t(side) + std::size_t(uc)]))
          continue;
        const double step = c.cell_m * ((dr && dc) ? std::sqrt(2.0) : 1.0);
        if (g[std::size_t(u)] + step < g[v]) {
          g[v] = g[std::size_t(u)] + step;
          parent[v] = u;
          open.push({g[v] + h(col, row), std::int32_t(v)});
        }
      }
  }
  if (!found) return std::nullopt;
  std::vector<core::Vec2> cells;
  for (std::int32_t v = goal_index; v >= 0; v = parent[std::size_t(v)])
    cells.push_back(centre(v % side, v / side));
  std::reverse(cells.begin(), cells.end());
  cells.front() = robot;
  cells.back() = goal_point;
  // String pulling on the grid: from each kept point, the farthest later cell in free sight.
  auto clear = [&](core::Vec2 a, core::Vec2 b) {
    const int steps = std::max(1, int(std::ceil(2.0 * norm(b - a) / c.cell_m)));
    for (int k = 1; k < steps; ++k) {
      int col = 0, row = 0;
      if (!cell_of(a + (double(k) / steps) * (b - a), col, row)) return false;
      const std::size_t idx = std::size_t(row) * std::size_t(side) + std::size_t(col);
      if (blocked[idx] && idx != start) return false;
    }
    return true;
  };
  std::vector<core::Vec2> out{cells.front()};
  for (std::size_t i = 0; i + 1 < cells.size();) {
    std::size_t j = cells.size() - 1;
    while (j > i + 1 && !clear(cells[i], cells[j])) --j;
    out.push_back(cells[j]);
    i = j;
  }
  for (std::size_t i = goal_segment + 1; i < path_ahead.size(); ++i) out.push_back(path_ahead[i]);
  return out;
}

}  // namespace floorcast::nav

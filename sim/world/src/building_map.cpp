#include "floorcast/sim_world/building_map.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "floorcast/artifacts/navmesh.hpp"
#include "floorcast/casters/scene.hpp"
#include "floorcast/core/error.hpp"

namespace floorcast::sim_world {

namespace {

constexpr double kMaxCastM = 16.0;  // above any LIDAR's range; rays are capped by the caller

bool same_point(core::Vec2 p, core::Vec2 q) { return core::norm(p - q) < 1e-6; }

// The rigid map taking segment (a0, b0) onto (a1, b1), a0 -> a1.
core::Pose2 segment_map(core::Vec2 a0, core::Vec2 b0, core::Vec2 a1, core::Vec2 b1) {
  const double phi =
      core::wrap_angle(std::atan2(b1.y - a1.y, b1.x - a1.x) - std::atan2(b0.y - a0.y, b0.x - a0.x));
  const double c = std::cos(phi), s = std::sin(phi);
  return {a1.x - (c * a0.x - s * a0.y), a1.y - (s * a0.x + c * a0.y), phi};
}

// Free cells reachable from p without crossing the door line (cells within one cell of the
// segment (a, b), extended by the car's margins, count as walls), up to `cap`.
std::size_t enclosed_area(const ModuleMap& m, core::Vec2 p, core::Vec2 a, core::Vec2 b,
                          std::size_t cap) {
  const auto& g = m.geometry();
  const double res = g.resolution_m(), len = core::norm(b - a);
  const core::Vec2 u = (1.0 / len) * (b - a), n{-u.y, u.x};
  auto wall = [&](core::CellIndex c) {
    if (m.blocks_cell(c)) return true;
    const core::Vec2 q = g.cell_center(c) - a;
    const double along = dot(q, u);
    return std::abs(dot(q, n)) <= res && along >= -kCarMarginM - res &&
           along <= len + kCarMarginM + res;
  };
  const auto start = g.cell_containing(p);
  if (!start || wall(*start)) return 0;
  std::vector<std::uint8_t> seen(g.cell_count(), 0);
  std::vector<core::CellIndex> todo{*start};
  seen[g.linear(*start)] = 1;
  std::size_t count = 0;
  while (!todo.empty() && count < cap) {
    const core::CellIndex c = todo.back();
    todo.pop_back();
    ++count;
    for (const core::CellIndex d :
         {core::CellIndex{c.row + 1, c.col}, core::CellIndex{c.row - 1, c.col},
          core::CellIndex{c.row, c.col + 1}, core::CellIndex{c.row, c.col - 1}}) {
      if (!g.contains(d) || seen[g.linear(d)] || wall(d)) continue;
      seen[g.linear(d)] = 1;
      todo.push_back(d);
    }
  }
  return count;
}

// Which way the car lies behind a lift door (returns the unit normal into it). The contract:
// away from the module's navmesh. Where the module's drawing includes the shaft (the campus:
// the shaft is free space, and the mesh runs into it), the mesh is on both sides; then the car
// is on the side whose free space, closed at the door line, is the smaller (the shaft, not the
// building).
core::Vec2 car_side(const ModuleMap& m, const std::string& id, core::Vec2 a, core::Vec2 b,
                    core::Vec2 n0) {
  const core::Vec2 mid = 0.5 * (a + b);
  if (const auto* planner = m.planner()) {
    const auto& free = planner->mesh().free_space;
    const bool plus = casters::inside_any(free, mid + 0.6 * n0);
    const bool minus = casters::inside_any(free, mid - 0.6 * n0);
    if (plus != minus) return plus ? -1.0 * n0 : n0;
  }
  constexpr std::size_t kCap = 400000;  // 1000 m2 at 5 cm: a building, not a shaft
  const double step = m.geometry().resolution_m() * 3;
  const std::size_t plus = enclosed_area(m, mid + step * n0, a, b, kCap);
  const std::size_t minus = enclosed_area(m, mid - step * n0, a, b, kCap);
  if (plus == minus)
    core::fail("world: lift ", id, " in module ", m.id(),
               ": cannot tell the car's side (the navmesh and the free space are alike on both "
               "sides of the door)");
  return plus < minus ? n0 : -1.0 * n0;
}

}  // namespace

bool LiftCar::inside(core::Vec2 p) const {
  const core::Vec2 l = local(p);
  return l.x >= 0 && l.x <= width_m && l.y >= kInsideDepthM && l.y <= depth_m;
}

std::array<casters::Segment, 3> LiftCar::walls() const {
  const core::Vec2 c0 = corner, c1 = corner + width_m * u;
  const core::Vec2 c2 = c1 + depth_m * n, c3 = c0 + depth_m * n;
  return {casters::Segment{c0, c3}, casters::Segment{c3, c2}, casters::Segment{c2, c1}};
}

casters::Segment LiftCar::door_line() const { return {corner, corner + width_m * u}; }

ModuleMap::ModuleMap(const manifest::ModuleSpec& spec, artifacts::OccupancyGrid grid,
                     std::optional<artifacts::NavMesh> mesh)
    : id_(spec.id),
      floor_(spec.floor),
      offset_(spec.building_offset_m),
      geometry_(grid.geometry()),
      grid_(std::move(grid)) {
  if (mesh) planner_ = std::make_unique<nav::MeshPlanner>(std::move(*mesh));
}

void ModuleMap::cover_cars() {
  const double res = geometry_.resolution_m();
  const core::Vec2 o = geometry_.origin_m();
  core::Vec2 lo = o, hi = o + core::Vec2{geometry_.width_m(), geometry_.height_m()};
  for (const auto& car : cars_)
    for (const core::Vec2 p :
         {car.corner, car.corner + car.width_m * car.u, car.corner + car.depth_m * car.n,
          car.corner + car.width_m * car.u + car.depth_m * car.n}) {
      lo = {std::min(lo.x, p.x), std::min(lo.y, p.y)};
      hi = {std::max(hi.x, p.x), std::max(hi.y, p.y)};
    }
  // Whole cells on the grid's own lattice, one more beyond the box for its walls.
  const int left = int(std::ceil((o.x - lo.x) / res - 1e-9)) + (lo.x < o.x ? 1 : 0);
  const int below = int(std::ceil((o.y - lo.y) / res - 1e-9)) + (lo.y < o.y ? 1 : 0);
  const int right = int(std::ceil((hi.x - o.x) / res - 1e-9)) - geometry_.cols();
  const int above = int(std::ceil((hi.y - o.y) / res - 1e-9)) - geometry_.rows();
  const int grow_right = right > 0 ? right + 1 : 0, grow_up = above > 0 ? above + 1 : 0;
  if (left == 0 && below == 0 && grow_right == 0 && grow_up == 0) return;
  const core::GridGeometry g(geometry_.rows() + below + grow_up,
                             geometry_.cols() + left + grow_right, res,
                             o - core::Vec2{left * res, below * res});
  artifacts::OccupancyGrid grid(g, artifacts::Cell::Occupied);
  for (int r = 0; r < geometry_.rows(); ++r)
    for (int c = 0; c < geometry_.cols(); ++c) grid.set({r + below, c + left}, grid_.at({r, c}));
  // The added cells are walls, except those reaching into a car (its walls are the exact
  // segments, which stop rays and the robot first).
  const double h = res / 2;
  for (int r = 0; r < g.rows(); ++r)
    for (int c = 0; c < g.cols(); ++c) {
      const int r0 = r - below, c0 = c - left;
      if (r0 >= 0 && r0 < geometry_.rows() && c0 >= 0 && c0 < geometry_.cols()) continue;
      for (const auto& car : cars_) {
        const core::Vec2 l = car.local(g.cell_center({r, c}));
        if (l.x > -h && l.x < car.width_m + h && l.y > -h && l.y < car.depth_m + h)
          grid.set({r, c}, artifacts::Cell::Free);
      }
    }
  geometry_ = g;
  grid_ = std::move(grid);
}

void ModuleMap::open_doorway(const Door& d) {
  const core::Vec2 e = d.b - d.a;
  const double len = core::norm(e);
  if (!(len > 0)) core::fail("world: door ", d.id, " in module ", id_, " has zero length");
  const core::Vec2 u = (1.0 / len) * e, n{-u.y, u.x};
  const double res = geometry_.resolution_m();
  const double reach = len + 2 * res;
  const core::CellIndex lo = geometry_.cell_of(core::Vec2{
      std::min(d.a.x, d.b.x) - reach / 2 - res, std::min(d.a.y, d.b.y) - reach / 2 - res});
  const core::CellIndex hi = geometry_.cell_of(core::Vec2{
      std::max(d.a.x, d.b.x) + reach / 2 + res, std::max(d.a.y, d.b.y) + reach / 2 + res});
  int opened = 0;
  for (int r = std::max(0, lo.row); r <= std::min(geometry_.rows() - 1, hi.row); ++r)
    for (int c = std::max(0, lo.col); c <= std::min(geometry_.cols() - 1, hi.col); ++c) {
      const core::Vec2 p = geometry_.cell_center({r, c}) - d.a;
      const double along = dot(p, u), across = std::abs(dot(p, n));
      if (across <= res && along >= res / 2 && along <= len - res / 2 &&
          grid_.at({r, c}) != artifacts::Cell::Free) {
        grid_.set({r, c}, artifacts::Cell::Free);
        ++opened;
      }
    }
  (void)opened;
}

std::size_t BuildingMap::index_of(int id) const {
  for (std::size_t i = 0; i < modules_.size(); ++i)
    if (modules_[i].id() == id) return i;
  std::string known;
  for (const auto& m : modules_) known += (known.empty() ? "" : ", ") + std::to_string(m.id());
  core::fail("unknown module ", id, " (the building has modules ", known, ")");
}

const ModuleMap& BuildingMap::module(int id) const { return modules_[index_of(id)]; }

BuildingMap BuildingMap::load(const std::filesystem::path& floors_dir,
                              const std::filesystem::path& building_file) {
  BuildingMap map(manifest::load_building(building_file));
  for (const auto& spec : map.building_.modules) {
    char name[16];
    std::snprintf(name, sizeof name, "%02d", spec.id);
    const auto dir = floors_dir / name;
    const auto grid_path = dir / "grid.h5", mesh_path = dir / "navmesh.h5";
    if (!std::filesystem::exists(grid_path))
      core::fail("world: module ", spec.id, ": ", grid_path.string(),
                 " is missing (build it with `make floors`)");
    auto grid = artifacts::read_grid_file(grid_path).grid;
    std::optional<artifacts::NavMesh> mesh;
    if (std::filesystem::exists(mesh_path)) mesh = artifacts::read_navmesh_file(mesh_path).mesh;
    map.modules_.emplace_back(spec, std::move(grid), std::move(mesh));
  }

  for (const auto& portal : map.building_.portals) {
    const std::array<std::pair<const manifest::PortalEnd*, const manifest::PortalEnd*>, 2> ends{
        {{&portal.from, &portal.to}, {&portal.to, &portal.from}}};
    for (const auto& [here, there] : ends) {
      ModuleMap& m = map.modules_[map.index_of(here->module)];
      const ModuleMap& other = map.modules_[map.index_of(there->module)];
      if (portal.kind == artifacts::PortalKind::Door) {
        m.doors_.push_back(
            {portal.id, here->a, here->b, there->module, m.offset() - other.offset()});
        continue;
      }
      // A lift: one car per door segment; portals of one shaft share it.
      auto car = std::find_if(m.cars_.begin(), m.cars_.end(), [&](const LiftCar& c) {
        return (same_point(c.a, here->a) && same_point(c.b, here->b)) ||
               (same_point(c.a, here->b) && same_point(c.b, here->a));
      });
      if (car == m.cars_.end()) {
        LiftCar c;
        c.id = portal.id;
        c.a = here->a;
        c.b = here->b;
        const double len = core::norm(c.b - c.a);
        if (!(len > 0)) core::fail("world: lift ", portal.id, " has a zero-length door");
        c.u = (1.0 / len) * (c.b - c.a);
        const core::Vec2 n0{-c.u.y, c.u.x};
        c.n = car_side(m, portal.id, c.a, c.b, n0);
        c.width_m = len + 2 * kCarMarginM;
        c.corner = c.a - kCarMarginM * c.u;
        m.cars_.push_back(c);
        car = m.cars_.end() - 1;
      } else {
        car->id += "+" + portal.id;
      }
      LiftCar::Destination d;
      d.portal = portal.id;
      d.module = there->module;
      d.to_other = segment_map(here->a, here->b, there->a, there->b);
      d.floors = std::abs(other.floor() - m.floor());
      if (d.floors == 0)
        core::fail("world: lift ", portal.id, " joins modules ", m.id(), " and ", other.id(),
                   " on the same floor");
      car->destinations.push_back(d);
    }
  }
  // The car at the other end of each destination, found by the other end's segment.
  for (auto& m : map.modules_)
    for (auto& car : m.cars_)
      for (auto& d : car.destinations) {
        const auto& other = map.modules_[map.index_of(d.module)];
        const core::Vec2 a = d.to_other.transform(car.a);
        for (std::size_t i = 0; i < other.cars_.size(); ++i)
          if (same_point(other.cars_[i].a, a) || same_point(other.cars_[i].b, a)) d.car = int(i);
        if (d.car < 0)
          core::fail("world: lift ", d.portal, ": no car at its end in module ", d.module);
      }

  for (auto& m : map.modules_) {
    m.cover_cars();
    for (const auto& d : m.doors_) m.open_doorway(d);
    m.caster_ = std::make_unique<casters::GridDdaCaster>(m.grid_, casters::Border::Wall, kMaxCastM);
  }
  return map;
}

std::optional<std::pair<int, core::Vec2>> BuildingMap::through_door(int m, core::Vec2 p) const {
  const ModuleMap& mm = module(m);
  for (const auto& d : mm.doors()) {
    const ModuleMap& other = module(d.to_module);
    const core::Vec2 q = p + d.shift;
    if (other.geometry().cell_containing(q)) return std::pair{d.to_module, q};
  }
  return std::nullopt;
}

bool BuildingMap::blocked(int m, core::CellIndex c) const {
  const ModuleMap& mm = module(m);
  if (mm.geometry().contains(c)) return mm.blocks_cell(c);
  const auto there = through_door(m, mm.geometry().cell_center(c));
  if (!there) return true;
  const ModuleMap& other = module(there->first);
  return other.blocks_cell(other.geometry().cell_of(there->second));
}

double BuildingMap::wall_distance(int m, core::Vec2 p, double reach, core::Vec2* nearest) const {
  const ModuleMap& mm = module(m);
  const auto& g = mm.geometry();
  const double res = g.resolution_m();
  const core::CellIndex lo = g.cell_of({p.x - reach, p.y - reach});
  const core::CellIndex hi = g.cell_of({p.x + reach, p.y + reach});
  double best = reach;
  for (int r = lo.row; r <= hi.row; ++r)
    for (int c = lo.col; c <= hi.col; ++c) {
      const core::Vec2 ll = g.cell_lower_left({r, c});
      // The closest point of the closed square to p.
      const core::Vec2 q{std::clamp(p.x, ll.x, ll.x + res), std::clamp(p.y, ll.y, ll.y + res)};
      const double dist = core::norm(q - p);
      if (dist >= best) continue;
      if (!blocked(m, {r, c})) continue;
      best = dist;
      if (nearest) *nearest = q;
    }
  return best;
}

BuildingMap::Hit BuildingMap::cast(int m, core::Vec2 p, core::Vec2 d, double max_m) const {
  const ModuleMap& mm = module(m);
  const double r = std::min(mm.caster().cast(p, d), max_m);
  if (r >= max_m) return {max_m, false};
  const core::Vec2 beyond = p + (r + 1e-6) * d;
  return {r, !mm.geometry().cell_containing(beyond).has_value()};
}

}  // namespace floorcast::sim_world

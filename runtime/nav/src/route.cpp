#include "floorcast/nav/route.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <queue>

#include "floorcast/core/error.hpp"

namespace floorcast::nav {

const char* to_string(LiftState s) {
  switch (s) {
    case LiftState::WaitAtDoor:
      return "wait_at_door";
    case LiftState::Enter:
      return "enter";
    case LiftState::Ride:
      return "ride";
    case LiftState::Leave:
      return "leave";
  }
  return "?";
}

void RouteOptions::validate() const {
  auto positive = [](double v, const char* name) {
    if (!(std::isfinite(v) && v > 0)) core::fail("route option ", name, " = ", v, ": expected > 0");
  };
  auto non_negative = [](double v, const char* name) {
    if (!(std::isfinite(v) && v >= 0))
      core::fail("route option ", name, " = ", v, ": expected >= 0");
  };
  non_negative(snap_tolerance_m, "snap_tolerance_m");
  non_negative(portal_tolerance_m, "portal_tolerance_m");
  positive(nominal_speed_mps, "nominal_speed_mps");
  non_negative(lift_wait_s, "lift_wait_s");
  non_negative(lift_ride_s_per_floor, "lift_ride_s_per_floor");
}

std::vector<int> Route::modules() const {
  std::vector<int> m;
  for (const auto& l : legs) m.push_back(l.module);
  return m;
}

RouteGraph::RouteGraph(const manifest::Building& building,
                       std::map<int, std::shared_ptr<const MeshPlanner>> planners,
                       RouteOptions options)
    : portals_(building.portals), planners_(std::move(planners)), options_(options) {
  options_.validate();
  for (const auto& m : building.modules) {
    offset_[m.id] = m.building_offset_m;
    floor_[m.id] = m.floor;
    if (!planners_.count(m.id) || !planners_.at(m.id))
      core::fail("route graph: no navigation mesh for module ", m.id);
    if (planners_.at(m.id)->module() != m.id)
      core::fail("route graph: the mesh given for module ", m.id, " is module ",
                 planners_.at(m.id)->module(), "'s");
  }
  // Nodes: both ends of every portal whose midpoints lie near enough to their meshes.
  for (std::size_t i = 0; i < portals_.size(); ++i) {
    const auto& p = portals_[i];
    End e[2];
    bool ok = true;
    const manifest::PortalEnd* sides[2] = {&p.from, &p.to};
    for (int s = 0; s < 2; ++s) {
      e[s].portal = int(i);
      e[s].module = sides[s]->module;
      e[s].mid = 0.5 * (sides[s]->a + sides[s]->b);
      e[s].near = planner(e[s].module).locate(e[s].mid);
      if (e[s].near.distance_m > options_.portal_tolerance_m) ok = false;
    }
    if (!ok) {
      unusable_.push_back(p.id);
      continue;
    }
    ends_.push_back(e[0]);
    ends_.push_back(e[1]);
  }
  edges_.resize(ends_.size());
  for (std::size_t i = 0; i < ends_.size(); i += 2) {
    const End &a = ends_[i], &b = ends_[i + 1];
    const auto& spec = portals_[std::size_t(a.portal)];
    const double across = norm(a.mid - a.near.point) + norm(b.mid - b.near.point);
    double cost = across / options_.nominal_speed_mps;
    if (spec.kind == artifacts::PortalKind::Lift)
      cost += options_.lift_wait_s +
              options_.lift_ride_s_per_floor * std::abs(floor_.at(a.module) - floor_.at(b.module));
    edges_[i].push_back({int(i + 1), cost, across, {}});
    edges_[i + 1].push_back({int(i), cost, across, {}});
  }
  // In-module edges between every pair of portal ends of a module (both directions share
  // one mesh path).
  for (std::size_t i = 0; i < ends_.size(); ++i)
    for (std::size_t j = i + 1; j < ends_.size(); ++j) {
      if (ends_[i].module != ends_[j].module) continue;
      const auto path = planner(ends_[i].module).path(ends_[i].near, ends_[j].near);
      if (!path) continue;
      const double c = path->length_m / options_.nominal_speed_mps;
      edges_[i].push_back({int(j), c, path->length_m, path->points});
      std::vector<core::Vec2> rev(path->points.rbegin(), path->points.rend());
      edges_[j].push_back({int(i), c, path->length_m, std::move(rev)});
    }
}

RouteGraph RouteGraph::load(const std::filesystem::path& floors_dir,
                            const manifest::Building& building, RouteOptions options) {
  std::map<int, std::shared_ptr<const MeshPlanner>> planners;
  for (const auto& m : building.modules) {
    char name[16];
    std::snprintf(name, sizeof name, "%02d", m.id);
    const auto file = floors_dir / name / "navmesh.h5";
    if (!std::filesystem::exists(file))
      core::fail(file.string(), ": no navigation mesh for module ", m.id,
                 " (make floors builds it)");
    auto mesh = artifacts::read_navmesh_file(file).mesh;
    if (mesh.module != m.id)
      core::fail(file.string(), ": holds module ", mesh.module, ", expected module ", m.id);
    planners[m.id] = std::make_shared<const MeshPlanner>(std::move(mesh));
  }
  return RouteGraph(building, std::move(planners), options);
}

const MeshPlanner& RouteGraph::planner(int module) const {
  const auto it = planners_.find(module);
  if (it == planners_.end()) core::fail("module ", module, " is not in the building");
  return *it->second;
}

std::size_t RouteGraph::edge_count() const {
  std::size_t n = 0;
  for (const auto& e : edges_) n += e.size();
  return n;
}

core::Vec2 RouteGraph::to_module_frame(core::Vec2 p, int from_module, int to_module) const {
  return p + offset_.at(from_module) - offset_.at(to_module);
}

Route RouteGraph::plan(ModulePoint from, ModulePoint to) const {
  const MeshPlanner& pa = planner(from.module);
  const MeshPlanner& pb = planner(to.module);
  const MeshLocation la = pa.locate_within(from.p, options_.snap_tolerance_m, "start");
  const MeshLocation lb = pb.locate_within(to.p, options_.snap_tolerance_m, "goal");

  // Dijkstra over the portal ends plus a start node S and a goal node G; the edges from S
  // and into G are mesh paths computed for this query.
  const std::size_t n = ends_.size(), S = n, G = n + 1;
  struct QEdge {
    std::size_t node;
    double cost_s, length_m;
    std::vector<core::Vec2> points;
  };
  std::vector<QEdge> from_start, to_goal(n);
  std::vector<std::uint8_t> reaches_goal(n, 0);
  const double v = options_.nominal_speed_mps;
  if (from.module == to.module)
    if (auto p = pa.path(la, lb))
      from_start.push_back({G, p->length_m / v, p->length_m, p->points});
  for (std::size_t i = 0; i < n; ++i) {
    if (ends_[i].module == from.module)
      if (auto p = pa.path(la, ends_[i].near))
        from_start.push_back({i, p->length_m / v, p->length_m, p->points});
    if (ends_[i].module == to.module)
      if (auto p = pb.path(ends_[i].near, lb)) {
        to_goal[i] = {G, p->length_m / v, p->length_m, p->points};
        reaches_goal[i] = 1;
      }
  }
  std::vector<double> dist(n + 2, std::numeric_limits<double>::infinity());
  std::vector<std::size_t> prev(n + 2, n + 2);
  std::vector<int> via(n + 2, -1);  // index of the edge into the node (in its list), -1: S edge
  using Item = std::pair<double, std::size_t>;
  std::priority_queue<Item, std::vector<Item>, std::greater<>> open;
  dist[S] = 0.0;
  open.emplace(0.0, S);
  while (!open.empty()) {
    const auto [d, u] = open.top();
    open.pop();
    if (d > dist[u]) continue;
    if (u == G) break;
    // `from`, not `u`: clang before 16 cannot capture a structured binding (make fuzz).
    auto relax = [&, from = u](std::size_t w, double c, int edge_index) {
      if (dist[from] + c < dist[w]) {
        dist[w] = dist[from] + c;
        prev[w] = from;
        via[w] = edge_index;
        open.emplace(dist[w], w);
      }
    };
    if (u == S) {
      for (std::size_t k = 0; k < from_start.size(); ++k)
        relax(from_start[k].node, from_start[k].cost_s, int(k));
      continue;
    }
    for (std::size_t k = 0; k < edges_[u].size(); ++k)
      relax(std::size_t(edges_[u][k].to), edges_[u][k].cost_s, int(k));
    if (reaches_goal[u]) relax(G, to_goal[u].cost_s, -1);
  }
  if (!std::isfinite(dist[G])) {
    if (from.module == to.module)
      core::fail("no route from (", from.p.x, ", ", from.p.y, ") to (", to.p.x, ", ", to.p.y,
                 ") in module ", from.module,
                 ": they lie in separate regions of the mesh and no portal path joins them");
    core::fail("no route from module ", from.module, " to module ", to.module,
               ": no portal path joins them (from the start ", from_start.size(),
               " portal(s) are reachable; ", unusable_.size(), " portal(s) off the meshes)");
  }
  // Walk back from G: the node sequence and the edges taken.
  std::vector<std::size_t> nodes{G};
  while (nodes.back() != S) nodes.push_back(prev[nodes.back()]);
  std::reverse(nodes.begin(), nodes.end());

  Route r;
  r.cost_s = dist[G];
  RouteLeg leg{from.module, {la.point}, 0.0};
  auto append = [](RouteLeg& l, const std::vector<core::Vec2>& pts) {
    for (const core::Vec2 p : pts)
      if (l.points.empty() || !(l.points.back() == p)) l.points.push_back(p);
  };
  for (std::size_t k = 1; k < nodes.size(); ++k) {
    const std::size_t a = nodes[k - 1], b = nodes[k];
    if (a == S) {
      append(leg, from_start[std::size_t(via[b])].points);
    } else if (b == G) {
      append(leg, to_goal[a].points);
    } else if (ends_[a].portal == ends_[b].portal) {  // crossing the portal
      const End &ea = ends_[a], &eb = ends_[b];
      const auto& spec = portals_[std::size_t(ea.portal)];
      append(leg, {ea.mid});
      HandOver h;
      h.portal_id = spec.id;
      h.kind = spec.kind;
      h.from_module = ea.module;
      h.to_module = eb.module;
      h.to_floor = floor_.at(eb.module);
      const core::Vec2 out = ea.mid - ea.near.point, in = eb.near.point - eb.mid;
      const double th_out = std::atan2(out.y, out.x), th_in = std::atan2(in.y, in.x);
      h.in_from = {ea.mid.x, ea.mid.y, th_out};
      // A door is driven straight through; a lift car is left the way the robot faces
      // after turning in it, into the new floor's module.
      h.in_to = {eb.mid.x, eb.mid.y, spec.kind == artifacts::PortalKind::Door ? th_out : th_in};
      r.handovers.push_back(h);
      r.legs.push_back(std::move(leg));
      leg = RouteLeg{eb.module, {eb.mid}, 0.0};
    } else {
      append(leg, edges_[a][std::size_t(via[b])].points);
    }
  }
  append(leg, {lb.point});
  r.legs.push_back(std::move(leg));
  for (auto& l : r.legs) {
    l.length_m = path_length(l.points);
    r.length_m += l.length_m;
  }
  return r;
}

}  // namespace floorcast::nav

namespace floorcast::nav {

std::string route_csv(const Route& route) {
  std::string out = "module,x,y\n";
  char line[96];
  for (const auto& leg : route.legs)
    for (const core::Vec2 p : leg.points) {
      std::snprintf(line, sizeof line, "%d,%.4f,%.4f\n", leg.module, p.x, p.y);
      out += line;
    }
  return out;
}

}  // namespace floorcast::nav

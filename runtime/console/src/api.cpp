#include "floorcast/console/api.hpp"

#include <arpa/inet.h>

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <charconv>
#include <cmath>
#include <numbers>

#include "floorcast/console/json.hpp"
#include "floorcast/core/error.hpp"
#include "floorcast/picture/picture.hpp"

namespace floorcast::console {

namespace {

void write_vec2(JsonWriter& w, core::Vec2 p) {
  w.begin_object().key("x").value(p.x).key("y").value(p.y).end_object();
}

// Points as one flat array [x0, y0, x1, y1, ...]: a thousand particles or a 360-beam scan
// become a few kilobytes instead of objects with repeated member names.
void write_points(JsonWriter& w, const std::vector<core::Vec2>& pts) {
  w.begin_array();
  for (const auto& p : pts) w.value(p.x).value(p.y);
  w.end_array();
}

}  // namespace

std::string site_json(const Site& site) {
  JsonWriter w;
  w.begin_object().key("name").value(site.name());
  w.key("modules").begin_array();
  for (const auto& m : site.modules()) {
    const auto& g = m.geometry;
    w.begin_object()
        .key("id")
        .value(m.id)
        .key("name")
        .value(m.name)
        .key("floor")
        .value(m.floor)
        .key("origin")
        .begin_array()
        .value(g.origin_m().x)
        .value(g.origin_m().y)
        .end_array()
        .key("resolution")
        .value(g.resolution_m())
        .key("rows")
        .value(g.rows())
        .key("cols")
        .value(g.cols())
        .key("map")
        .value(core::str_cat("/api/map/", m.id, ".png"))
        .end_object();
  }
  w.end_array();
  w.key("floors").begin_array();
  for (const int f : site.floors()) {
    w.begin_object().key("floor").value(f).key("modules").begin_array();
    for (const auto& m : site.modules())
      if (m.floor == f) w.value(m.id);
    w.end_array().end_object();
  }
  w.end_array();
  w.key("portals").begin_array();
  for (const auto& p : site.portals()) {
    w.begin_object().key("id").value(p.id).key("kind").value(p.kind);
    w.key("ends").begin_array();
    w.begin_object().key("module").value(p.module_a).key("a");
    write_vec2(w, p.a0);
    w.key("b");
    write_vec2(w, p.a1);
    w.end_object();
    w.begin_object().key("module").value(p.module_b).key("a");
    write_vec2(w, p.b0);
    w.key("b");
    write_vec2(w, p.b1);
    w.end_object();
    w.end_array().end_object();
  }
  w.end_array().end_object();
  return w.take();
}

std::string status_json(const robot::Status& s, std::span<const double> recent_total_ms) {
  JsonWriter w;
  w.begin_object();
  w.key("sequence").value(s.sequence);
  w.key("t").value(s.t_s);
  w.key("state").value(robot::to_string(s.state));
  w.key("message").value(s.message);
  w.key("module").value(s.module);
  w.key("floor").value(s.floor);
  w.key("localized").value(s.localized);
  w.key("pose")
      .begin_object()
      .key("x")
      .value(s.pose.x)
      .key("y")
      .value(s.pose.y)
      .key("theta")
      .value(s.pose.theta)
      .end_object();
  w.key("covariance").begin_array();
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) w.value(s.covariance(r, c));
  w.end_array();
  // The 2-sigma ellipse of the position (the xy block): semi-axes 2*sqrt(eigenvalue), the
  // major axis at `angle` from +x. Two sigma in two dimensions holds 86 % of a Gaussian
  // (chi-square with 2 degrees of freedom at 4).
  {
    const Eigen::Matrix2d xy = s.covariance.topLeftCorner<2, 2>();
    Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d> eig(xy);
    const Eigen::Vector2d ev = eig.eigenvalues().cwiseMax(0.0);  // ascending
    const Eigen::Vector2d major = eig.eigenvectors().col(1);
    // An axis has no sign: report its angle in (-pi/2, pi/2].
    double angle = std::atan2(major.y(), major.x());
    if (angle <= -std::numbers::pi / 2) angle += std::numbers::pi;
    if (angle > std::numbers::pi / 2) angle -= std::numbers::pi;
    w.key("ellipse")
        .begin_object()
        .key("major")
        .value(2.0 * std::sqrt(ev(1)))
        .key("minor")
        .value(2.0 * std::sqrt(ev(0)))
        .key("angle")
        .value(angle)
        .end_object();
  }
  w.key("heading_sigma").value(std::sqrt(std::max(0.0, s.covariance(2, 2))));
  w.key("lost").value(s.lost);
  w.key("particles").begin_array();
  for (const auto& p : s.particles) w.value(p.x).value(p.y).value(p.theta);
  w.end_array();
  w.key("scan");
  write_points(w, s.scan);
  w.key("path");
  write_points(w, s.path);
  w.key("has_goal").value(s.has_goal);
  w.key("goal_module").value(s.goal_module);
  w.key("goal");
  write_vec2(w, s.goal);
  w.key("progress").value(s.progress);
  w.key("battery")
      .begin_object()
      .key("fraction")
      .value(s.battery.fraction())
      .key("charge_mah")
      .value(s.battery.charge_mah)
      .key("capacity_mah")
      .value(s.battery.capacity_mah)
      .key("voltage_v")
      .value(s.battery.voltage_v)
      .key("current_a")
      .value(s.battery.current_a)
      .key("charging_state")
      .value(s.battery.charging_state)
      .end_object();
  w.key("cycle")
      .begin_object()
      .key("sensors_ms")
      .value(s.cycle.sensors_ms)
      .key("lidar_ms")
      .value(s.cycle.lidar_ms)
      .key("localization_ms")
      .value(s.cycle.localization_ms)
      .key("navigation_ms")
      .value(s.cycle.navigation_ms)
      .key("total_ms")
      .value(s.cycle.total_ms)
      .end_object();
  w.key("recent_total_ms").begin_array();
  for (const double v : recent_total_ms) w.value(v);
  w.end_array();
  w.end_object();
  return w.take();
}

namespace {

const double* number_member(const FlatObject& o, const char* name) {
  const auto it = o.members.find(name);
  if (it == o.members.end()) return nullptr;
  if (!std::holds_alternative<double>(it->second))
    core::fail("member \"", name, "\": expected a number, got a string");
  return &std::get<double>(it->second);
}

double required_number(const FlatObject& o, const char* name, const std::string& kind) {
  const double* v = number_member(o, name);
  if (!v) core::fail("member \"", name, "\": required for kind \"", kind, "\"");
  return *v;
}

}  // namespace

robot::Request parse_request(std::string_view body, const Site& site) {
  const FlatObject o = parse_flat_object(body);
  for (const auto& [name, value] : o.members)
    if (name != "kind" && name != "module" && name != "x" && name != "y" && name != "theta")
      core::fail("member \"", name, "\": unknown (expected kind, module, x, y, theta)");
  const auto k = o.members.find("kind");
  if (k == o.members.end()) core::fail("member \"kind\": required");
  if (!std::holds_alternative<std::string>(k->second))
    core::fail("member \"kind\": expected a string");
  const std::string& kind = std::get<std::string>(k->second);

  using Kind = robot::Request::Kind;
  robot::Request r;
  bool needs_module = true, needs_xy = false, needs_theta = false;
  if (kind == "set_start") {
    r.kind = Kind::set_start;
    needs_xy = needs_theta = true;
  } else if (kind == "global") {
    r.kind = Kind::global;
  } else if (kind == "set_goal") {
    r.kind = Kind::set_goal;
    needs_xy = true;
  } else if (kind == "stop" || kind == "resume") {
    r.kind = kind == "stop" ? Kind::stop : Kind::resume;
    needs_module = false;
  } else {
    core::fail("member \"kind\": \"", kind,
               "\" is not one of set_start, global, set_goal, stop, resume");
  }
  if (!needs_module) return r;

  const double module = required_number(o, "module", kind);
  if (module != std::floor(module) || std::abs(module) > 1e6)
    core::fail("member \"module\": expected a module id, got ", module);
  const SiteModule* m = site.find(int(module));
  if (!m) core::fail("member \"module\": no module ", int(module), " in the site");
  r.module = m->id;
  if (needs_xy) {
    const double x = required_number(o, "x", kind), y = required_number(o, "y", kind);
    const auto& g = m->geometry;
    const core::Vec2 lo = g.origin_m(), hi = lo + core::Vec2{g.width_m(), g.height_m()};
    if (x < lo.x || x > hi.x)
      core::fail("member \"x\": ", x, " m is outside module ", m->id, "'s map [", lo.x, ", ", hi.x,
                 "]");
    if (y < lo.y || y > hi.y)
      core::fail("member \"y\": ", y, " m is outside module ", m->id, "'s map [", lo.y, ", ", hi.y,
                 "]");
    r.pose.x = x;
    r.pose.y = y;
  }
  if (needs_theta) {
    const double theta = required_number(o, "theta", kind);
    if (std::abs(theta) > 100.0)
      core::fail("member \"theta\": ", theta, " rad (expected radians, |theta| <= 100)");
    r.pose.theta = core::wrap_angle(theta);
  }
  return r;
}

std::vector<std::uint8_t> map_png(const artifacts::OccupancyGrid& grid) {
  const auto& g = grid.geometry();
  const int factor = std::max((g.cols() + kMaxMapSide - 1) / kMaxMapSide,
                              (g.rows() + kMaxMapSide - 1) / kMaxMapSide);
  const int w = (g.cols() + factor - 1) / factor, h = (g.rows() + factor - 1) / factor;
  picture::Canvas canvas(w, h, picture::kLightGrey);
  const picture::Rgb free = picture::kWhite, wall{40, 40, 40}, unknown{190, 190, 190};
  for (int ir = 0; ir < h; ++ir) {
    for (int ic = 0; ic < w; ++ic) {
      bool occupied = false, any_free = false;
      // Image row ir (from the top) covers grid rows counted down from the top edge.
      const int row_hi = g.rows() - 1 - ir * factor;
      for (int dr = 0; dr < factor && !occupied; ++dr) {
        const int row = row_hi - dr;
        if (row < 0) break;
        for (int dc = 0; dc < factor; ++dc) {
          const int col = ic * factor + dc;
          if (col >= g.cols()) break;
          const auto c = grid.at({row, col});
          if (c == artifacts::Cell::Occupied) {
            occupied = true;
            break;
          }
          any_free = any_free || c == artifacts::Cell::Free;
        }
      }
      canvas.set(ic, ir, occupied ? wall : any_free ? free : unknown);
    }
  }
  return picture::encode_png(canvas);
}

bool Address::loopback() const {
  in_addr v4{};
  if (inet_pton(AF_INET, host.c_str(), &v4) == 1) return (ntohl(v4.s_addr) >> 24) == 127;
  in6_addr v6{};
  if (inet_pton(AF_INET6, host.c_str(), &v6) == 1) return IN6_IS_ADDR_LOOPBACK(&v6);
  return false;
}

Address parse_address(std::string_view text) {
  const auto colon = text.rfind(':');
  if (colon == std::string_view::npos)
    core::fail("address '", text, "': expected HOST:PORT, e.g. 127.0.0.1:8080");
  std::string_view host = text.substr(0, colon);
  const std::string_view port = text.substr(colon + 1);
  int p = -1;
  const auto r = std::from_chars(port.data(), port.data() + port.size(), p);
  if (port.empty() || r.ec != std::errc() || r.ptr != port.data() + port.size() || p < 0 ||
      p > 65535)
    core::fail("address '", text, "': port '", port, "' is not a number 0..65535");
  Address a;
  a.port = p;
  if (host == "localhost") {
    a.host = "127.0.0.1";
    return a;
  }
  if (host.size() >= 2 && host.front() == '[' && host.back() == ']') {
    a.host = std::string(host.substr(1, host.size() - 2));
    in6_addr v6{};
    if (inet_pton(AF_INET6, a.host.c_str(), &v6) != 1)
      core::fail("address '", text, "': '", a.host, "' is not an IPv6 address");
    return a;
  }
  a.host = std::string(host);
  in_addr v4{};
  if (inet_pton(AF_INET, a.host.c_str(), &v4) != 1)
    core::fail("address '", text, "': host '", a.host,
               "' is not an IPv4 address (a.b.c.d), localhost or [IPv6]");
  return a;
}

}  // namespace floorcast::console

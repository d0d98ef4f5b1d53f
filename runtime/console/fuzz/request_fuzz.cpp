// libFuzzer target of the console's request reader (POST /api/request bodies come from any
// browser on the machine). Oracle: every input is accepted or refused with core::Error, never
// anything else; an accepted flat object written back with JsonWriter reads again to the same
// members (numbers to the writer's seven digits); an accepted request names a module of the site
// and, when it has a position, one inside that module's map.
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <string_view>

#include "floorcast/console/api.hpp"
#include "floorcast/console/json.hpp"
#include "floorcast/core/error.hpp"

namespace fc = floorcast;

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const fc::console::Site site(
      "fuzz", {{0, "a", 0, fc::core::GridGeometry(120, 200, 0.05), "a.h5"},
               {3, "b", 1, fc::core::GridGeometry(80, 120, 0.05, {2.0, 1.0}), "b.h5"}});
  const std::string_view text(reinterpret_cast<const char*>(data), size);

  fc::console::FlatObject obj;
  try {
    obj = fc::console::parse_flat_object(text);
  } catch (const fc::core::Error&) {
    return 0;
  }
  fc::console::JsonWriter w;
  w.begin_object();
  for (const auto& [name, value] : obj.members) {
    w.key(name);
    if (const auto* s = std::get_if<std::string>(&value))
      w.value(*s);
    else
      w.value(std::get<double>(value));
  }
  w.end_object();
  const auto again = fc::console::parse_flat_object(w.str());  // must not throw
  if (again.members.size() != obj.members.size()) std::abort();
  for (const auto& [name, value] : obj.members) {
    const auto it = again.members.find(name);
    if (it == again.members.end() || it->second.index() != value.index()) std::abort();
    if (const auto* s = std::get_if<std::string>(&value)) {
      if (std::get<std::string>(it->second) != *s) std::abort();
    } else {
      const double a = std::get<double>(value), b = std::get<double>(it->second);
      if (std::abs(a - b) > 1e-6 * std::max(1.0, std::abs(a)) && !(std::abs(a) < 1e-300))
        std::abort();
    }
  }

  try {
    const auto r = fc::console::parse_request(text, site);
    using Kind = fc::robot::Request::Kind;
    if (r.kind == Kind::stop || r.kind == Kind::resume) return 0;
    const auto* m = site.find(r.module);
    if (!m) std::abort();
    if (r.kind != Kind::global) {
      const auto o = m->geometry.origin_m();
      if (!(r.pose.x >= o.x && r.pose.x <= o.x + m->geometry.width_m() && r.pose.y >= o.y &&
            r.pose.y <= o.y + m->geometry.height_m()))
        std::abort();
      if (!std::isfinite(r.pose.theta) || std::abs(r.pose.theta) > 3.1416) std::abort();
    }
  } catch (const fc::core::Error&) {
  }
  return 0;
}

#include "floorcast/roomba/config.hpp"

#include <yaml-cpp/yaml.h>

#include <cmath>
#include <functional>
#include <map>
#include <string>

#include "floorcast/core/error.hpp"
#include "floorcast/core/file_io.hpp"
#include "floorcast/core/units.hpp"

namespace floorcast::roomba {
namespace {

// A key's number: bare in the unit its name carries (wheel_base_m, watchdog_s), or with a unit
// of that kind (23.5cm, 500ms, 200mm/s), as --set and the other YAML files take them
// (core::parse_in_unit, docs/conventions.md).
double number(const YAML::Node& v, std::string_view source, const std::string& key) {
  if (!v.IsScalar())
    core::fail(source, ":", v.Mark().line + 1, ": roomba.", key, ": expected a number");
  double d = 0;
  if (YAML::convert<double>::decode(v, d)) {
    if (std::isfinite(d)) return d;
  } else if (const std::string_view unit = core::unit_of_key(key); !unit.empty()) {
    return core::parse_in_unit(v.Scalar(), unit,
                               core::str_cat(source, ":", v.Mark().line + 1, ": roomba.", key));
  }
  core::fail(source, ":", v.Mark().line + 1, ": roomba.", key, ": '", v.Scalar(),
             "' is not a finite number");
}

}  // namespace

RoombaConfig parse_roomba_config(std::string_view text, std::string_view source) {
  YAML::Node root;
  try {
    root = YAML::Load(std::string(text));
  } catch (const YAML::ParserException& e) {
    core::fail(source, ":", e.mark.line + 1, ": not valid YAML: ", e.msg);
  }
  RoombaConfig c;
  if (!root || root.IsNull()) return c;
  if (!root.IsMap()) core::fail(source, ": expected a mapping with a `roomba:` section");
  YAML::Node section;
  for (const auto& kv : root) {
    if (kv.first.as<std::string>() != "roomba")
      core::fail(source, ":", kv.first.Mark().line + 1, ": unknown section '",
                 kv.first.as<std::string>(), "' (expected roomba)");
    section = kv.second;
  }
  if (!section || section.IsNull()) return c;
  if (!section.IsMap())
    core::fail(source, ":", section.Mark().line + 1, ": roomba: expected a mapping");
  DriverConfig& d = c.driver;
  auto seconds_of = [](core::Duration& field) {
    return [&field](double s) { field = core::seconds(s); };
  };
  const std::map<std::string, std::function<void(double)>> numbers{
      {"counts_per_rev", [&](double v) { d.wheels.counts_per_rev = v; }},
      {"wheel_diameter_m", [&](double v) { d.wheels.wheel_diameter_m = v; }},
      {"wheel_base_m", [&](double v) { d.wheels.wheel_base_m = v; }},
      {"max_wheel_speed_mps", [&](double v) { d.max_wheel_speed_mps = v; }},
      {"max_turn_rate_radps", [&](double v) { d.max_turn_rate_radps = v; }},
      {"max_accel_mps2", [&](double v) { d.max_accel_mps2 = v; }},
      {"watchdog_s", seconds_of(d.watchdog)},
      {"stream_timeout_s", seconds_of(d.stream_timeout)},
      {"init_timeout_s", seconds_of(d.init_timeout)},
      {"reconnect_min_s", seconds_of(d.reconnect_min)},
      {"reconnect_max_s", seconds_of(d.reconnect_max)},
      {"low_battery_v", [&](double v) { d.low_battery_v = v; }},
      {"baud",
       [&](double v) {
         if (v != 115200 && v != 57600) core::fail("expected 115200 (500/600) or 57600 (400)");
         c.baud = int(v);
       }},
  };
  for (const auto& kv : section) {
    const std::string key = kv.first.as<std::string>();
    const int line = kv.first.Mark().line + 1;
    if (key == "mode") {
      const std::string m = kv.second.IsScalar() ? kv.second.Scalar() : "";
      if (m == "safe")
        d.mode = Mode::safe;
      else if (m == "full")
        d.mode = Mode::full;
      else
        core::fail(source, ":", line, ": roomba.mode: '", m, "': expected safe or full");
      continue;
    }
    const auto it = numbers.find(key);
    if (it == numbers.end()) core::fail(source, ":", line, ": unknown key roomba.", key);
    const double v = number(kv.second, source, key);
    try {
      it->second(v);
    } catch (const core::Error& e) {
      core::fail(source, ":", line, ": roomba.", key, ": ", e.what());
    }
  }
  try {
    d.validate();
  } catch (const core::Error& e) {
    core::fail(source, ": ", e.what());
  }
  return c;
}

RoombaConfig load_roomba_config(const std::filesystem::path& path) {
  return parse_roomba_config(core::read_file(path, std::size_t{1} << 20), path.string());
}

}  // namespace floorcast::roomba

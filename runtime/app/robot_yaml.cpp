#include "robot_yaml.hpp"

#include <yaml-cpp/yaml.h>

#include <cmath>
#include <cstdio>
#include <functional>
#include <initializer_list>
#include <map>
#include <set>

#include "floorcast/console/api.hpp"
#include "floorcast/core/error.hpp"
#include "floorcast/core/file_io.hpp"
#include "floorcast/core/units.hpp"
#include "floorcast/io/udp_socket.hpp"

namespace floorcast::app {
namespace {

// One key's node with the place to name in a message.
struct Field {
  const YAML::Node& node;
  std::string_view source;
  std::string key;  // dotted: start.mode
  int line;

  template <typename... Args>
  [[noreturn]] void fail(Args&&... args) const {
    core::fail(source, ":", line, ": ", key, ": ", std::forward<Args>(args)...);
  }

  std::string text() const {
    if (!node.IsScalar()) fail("expected a string");
    return node.Scalar();
  }
  std::string absolute_path() const {
    std::string p = text();
    if (p.empty() || p.front() != '/') fail("'", p, "' is not an absolute path");
    return p;
  }
  bool boolean() const {
    if (node.IsScalar()) try {
        return node.as<bool>();
      } catch (const YAML::Exception&) {
      }
    fail("expected true or false");
  }
  int module_id() const {
    if (node.IsScalar()) try {
        const long long v = node.as<long long>();
        if (v >= 0 && v <= 1'000'000) return int(v);
      } catch (const YAML::Exception&) {
      }
    fail("expected a module id (an integer >= 0)");
  }
  // A number in `unit` (m, rad): bare, or with a unit of its kind (150cm, 90deg), the
  // convention of --start, --goal and --set (core::parse_in_unit, docs/conventions.md).
  double quantity(std::string_view unit) const {
    double d = 0;
    if (node.IsScalar() && YAML::convert<double>::decode(node, d)) {
      if (!std::isfinite(d)) fail("expected a finite number");
      return d;
    }
    if (!node.IsScalar()) fail("expected a number (", unit, ")");
    return core::parse_in_unit(node.Scalar(), unit, core::str_cat(source, ":", line, ": ", key));
  }
  // A sequence of quantities, one unit each.
  std::vector<double> quantities(std::initializer_list<std::string_view> units,
                                 const char* form) const {
    if (!node.IsSequence() || node.size() != units.size()) fail("expected ", form);
    std::vector<double> out;
    std::size_t i = 0;
    for (const std::string_view unit : units) {
      out.push_back(
          Field{node[i], source, key + "[" + std::to_string(i) + "]", node[i].Mark().line + 1}
              .quantity(unit));
      ++i;
    }
    return out;
  }
};

// Calls `handlers[key]` for every key of `map`, refusing unknown and repeated keys.
void for_each_key(const YAML::Node& map, std::string_view source, const std::string& prefix,
                  const std::map<std::string, std::function<void(const Field&)>>& handlers) {
  std::string expected;
  for (const auto& [k, _] : handlers) expected += (expected.empty() ? "" : ", ") + k;
  std::set<std::string> seen;
  for (const auto& kv : map) {
    const int line = kv.first.Mark().line + 1;
    const std::string key = kv.first.IsScalar() ? kv.first.Scalar() : "";
    const auto it = handlers.find(key);
    if (it == handlers.end())
      core::fail(source, ":", line, ": unknown key '", prefix, key, "' (expected ", expected, ")");
    if (!seen.insert(key).second) core::fail(source, ":", line, ": ", prefix, key, " given twice");
    it->second(Field{kv.second, source, prefix + key, line});
  }
}

std::string format_number(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.17g", v);
  return buf;
}

}  // namespace

RobotYaml parse_robot_yaml(std::string_view text, std::string_view source) {
  YAML::Node root;
  try {
    root = YAML::Load(std::string(text));
  } catch (const YAML::ParserException& e) {
    core::fail(source, ":", e.mark.line + 1, ": not valid YAML: ", e.msg);
  }
  if (!root || root.IsNull())
    core::fail(source, ": empty (it must name at least roomba, lidar and the site)");
  if (!root.IsMap()) core::fail(source, ":", root.Mark().line + 1, ": expected a mapping of keys");
  RobotYaml r;
  int start_line = 0;
  const auto path_into = [](std::string& out) {
    return [&out](const Field& f) { out = f.absolute_path(); };
  };
  for_each_key(
      root, source, "",
      {
          {"bundle", path_into(r.bundle)},
          {"floors", path_into(r.floors)},
          {"building", path_into(r.building)},
          {"roomba", path_into(r.roomba)},
          {"lidar",
           [&](const Field& f) {
             const std::string s = f.text();
             if (s.rfind("serial:", 0) == 0) {
               if (s.size() < 8 || s[7] != '/') f.fail("'", s, "': expected serial:/ABSOLUTE/PATH");
             } else if (s.rfind("udp://", 0) == 0) {
               try {
                 io::UdpEndpoint::parse(std::string_view(s).substr(6));
               } catch (const core::Error& e) {
                 f.fail(e.what());
               }
             } else {
               f.fail("'", s, "': expected serial:/dev/rplidar or udp://ADDR:PORT (lidar-bridge)");
             }
             r.lidar = s;
           }},
          {"start",
           [&](const Field& f) {
             start_line = f.line;
             if (!f.node.IsMap()) f.fail("expected a mapping (mode, module, pose)");
             for_each_key(f.node, source, "start.",
                          {{"mode",
                            [&](const Field& m) {
                              const std::string s = m.node.IsScalar() ? m.node.Scalar() : "";
                              if (s == "resume")
                                r.start = StartMode::resume;
                              else if (s == "global")
                                r.start = StartMode::global;
                              else if (s == "pose")
                                r.start = StartMode::pose;
                              else
                                m.fail("'", s, "': expected resume, global or pose");
                            }},
                           {"module", [&](const Field& m) { r.module = m.module_id(); }},
                           {"pose", [&](const Field& m) {
                              const auto v = m.quantities(
                                  {"m", "m", "rad"},
                                  "[x, y, theta] (m, m, rad, or with units: [2m, 150cm, 90deg])");
                              r.pose = core::Pose2{v[0], v[1], v[2]};
                            }}});
           }},
          {"goal",
           [&](const Field& f) {
             if (!f.node.IsMap()) f.fail("expected a mapping (module, point)");
             RobotGoal g;
             bool has_module = false, has_point = false;
             for_each_key(f.node, source, "goal.",
                          {{"module",
                            [&](const Field& m) {
                              g.module = m.module_id();
                              has_module = true;
                            }},
                           {"point", [&](const Field& m) {
                              const auto v = m.quantities({"m", "m"},
                                                          "[x, y] (m, or with units: [2m, 150cm])");
                              g.point = {v[0], v[1]};
                              has_point = true;
                            }}});
             if (!has_module || !has_point) f.fail("needs both module and point");
             r.goal = g;
           }},
          {"console",
           [&](const Field& f) {
             if (!f.node.IsMap()) f.fail("expected a mapping (address, allow_remote)");
             int address_line = f.line;
             for_each_key(
                 f.node, source, "console.",
                 {{"address",
                   [&](const Field& m) {
                     r.console = m.text();
                     address_line = m.line;
                   }},
                  {"allow_remote", [&](const Field& m) { r.console_allow_remote = m.boolean(); }}});
             if (r.console.empty()) f.fail("needs address (HOST:PORT)");
             const Field a{f.node, source, "console.address", address_line};
             console::Address parsed;
             try {
               parsed = console::parse_address(r.console);
             } catch (const core::Error& e) {
               a.fail(e.what());
             }
             if (!parsed.loopback() && !r.console_allow_remote)
               a.fail("'", r.console,
                      "' is not a loopback address: the console can drive the robot and has no "
                      "authentication; set console.allow_remote: true to serve it anyway");
           }},
          {"state", path_into(r.state)},
          {"events", path_into(r.events)},
          {"estimate", path_into(r.estimate)},
          {"telemetry", path_into(r.telemetry)},
          {"record", path_into(r.record)},
          {"mcl_config", path_into(r.mcl_config)},
          {"roomba_config", path_into(r.roomba_config)},
          {"sounds", path_into(r.sounds)},
          {"quiet", [&](const Field& f) { r.quiet = f.boolean(); }},
          {"set",
           [&](const Field& f) {
             if (!f.node.IsSequence()) f.fail("expected a list of section.key=value strings");
             for (std::size_t i = 0; i < f.node.size(); ++i) {
               const Field e{f.node[i], source, "set[" + std::to_string(i) + "]",
                             f.node[i].Mark().line + 1};
               const std::string s = e.text();
               const auto eq = s.find('=');
               const auto dot = s.find('.');
               if (eq == std::string::npos || dot == std::string::npos || dot == 0 || dot > eq ||
                   eq + 1 == s.size())
                 e.fail("'", s, "': expected section.key=value");
               r.set.push_back(s);
             }
           }},
      });

  // Which keys go together.
  const auto whole = [&](auto&&... args) -> void { core::fail(source, ": ", args...); };
  if (r.roomba.empty()) whole("roomba is required (the Roomba's port, e.g. /dev/roomba)");
  if (r.lidar.empty()) whole("lidar is required (serial:/dev/rplidar or udp://ADDR:PORT)");
  if (!r.bundle.empty() && (!r.floors.empty() || !r.building.empty()))
    whole("give bundle, or floors with building, not both");
  if (r.bundle.empty() && (r.floors.empty() || r.building.empty()))
    whole("bundle (a deployed bundle), or floors with building, is required");
  if (start_line == 0) whole("start is required (mode: resume, global or pose)");
  const auto at_start = [&](auto&&... args) -> void {
    core::fail(source, ":", start_line, ": start: ", args...);
  };
  switch (r.start) {
    case StartMode::resume:
      if (r.state.empty()) at_start("mode resume needs state (the state file)");
      if (r.pose && !r.module) at_start("pose needs module");
      break;
    case StartMode::global:
      if (!r.module) at_start("mode global needs module");
      if (r.pose) at_start("mode global takes no pose (did you mean mode: pose?)");
      break;
    case StartMode::pose:
      if (!r.module || !r.pose) at_start("mode pose needs module and pose");
      break;
  }
  return r;
}

RobotYaml load_robot_yaml(const std::filesystem::path& path) {
  return parse_robot_yaml(core::read_file(path, std::size_t{1} << 20), path.string());
}

std::vector<std::string> run_arguments(const RobotYaml& r, bool state_file_exists) {
  std::vector<std::string> a;
  const auto add = [&a](const char* option, const std::string& value) {
    if (value.empty()) return;
    a.emplace_back(option);
    a.push_back(value);
  };
  add("--bundle", r.bundle);
  add("--floors", r.floors);
  add("--building", r.building);
  add("--roomba", r.roomba);
  add("--lidar", r.lidar);
  StartMode mode = r.start;
  if (mode == StartMode::resume && !state_file_exists) {
    if (!r.module)
      core::fail("start: mode resume: the state file ", r.state,
                 " does not exist yet and start.module is not given: nothing to start from");
    mode = r.pose ? StartMode::pose : StartMode::global;
  }
  switch (mode) {
    case StartMode::resume:
      a.emplace_back("--resume");
      break;
    case StartMode::global:
      add("--global", std::to_string(*r.module));
      break;
    case StartMode::pose:
      add("--start", std::to_string(*r.module) + ":" + format_number(r.pose->x) + "," +
                         format_number(r.pose->y) + "," + format_number(r.pose->theta));
      break;
  }
  if (r.goal)
    add("--goal", std::to_string(r.goal->module) + ":" + format_number(r.goal->point.x) + "," +
                      format_number(r.goal->point.y));
  add("--http", r.console);
  if (r.console_allow_remote) a.emplace_back("--http-allow-remote");
  add("--state", r.state);
  add("--events", r.events);
  add("--estimate", r.estimate);
  add("--telemetry", r.telemetry);
  add("--record", r.record);
  add("--config", r.mcl_config);
  add("--roomba-config", r.roomba_config);
  add("--sounds", r.sounds);
  for (const auto& s : r.set) add("--set", s);
  if (r.quiet) a.emplace_back("--quiet");
  return a;
}

}  // namespace floorcast::app

#include "config_options.hpp"

#include <algorithm>
#include <cctype>
#include <iostream>

#include "floorcast/core/error.hpp"
#include "floorcast/core/parse.hpp"
#include "floorcast/replay/replay.hpp"

namespace floorcast::app {

mcl::MclConfig ConfigOptions::build() const {
  mcl::MclConfig c;
  if (!file.empty()) c = mcl::load_config_file(file);
  for (const auto& s : sets) mcl::apply_config_override(c, s);
  c.validate();
  return c;
}

void add_config_options(CLI::App& cmd, ConfigOptions& o) {
  cmd.add_option("--config", o.file, "MCL configuration (YAML; docs/mcl.md)");
  cmd.add_option("--set", o.sets, "override one parameter: section.key=value (repeatable)");
  cmd.add_flag("--print-config", o.print, "print the effective configuration and exit");
}

std::uint64_t LogOptions::max_bytes(std::string_view command) const {
  // 1 MiB .. 64 GiB: the cap is a guard against inflating bombs, not a quota.
  if (max_mib < 1 || max_mib > (std::uint64_t{1} << 16))
    core::fail(command, ": --max-log-mib ", max_mib, ": expected 1 .. 65536 (MiB)");
  return max_mib << 20;
}

logs::Log LogOptions::read(const std::string& path, std::string_view command) const {
  logs::LogReadOptions o;
  o.max_text_bytes = max_bytes(command);
  logs::Log log = logs::read_log_file(path, o);
  const std::string note = logs::time_order_note(log, path);
  if (!note.empty()) std::cerr << "floorcast " << command << ": note: " << note << "\n";
  return log;
}

void add_log_options(CLI::App& cmd, LogOptions& o) {
  cmd.add_option("--max-log-mib", o.max_mib,
                 "refuse a log whose text (inflated, for .gz) exceeds this many MiB")
      ->capture_default_str();
}

std::uint64_t parse_seed(const std::string& text, std::string_view what) {
  const bool digits =
      !text.empty() && text.size() <= 20 &&
      std::all_of(text.begin(), text.end(), [](unsigned char c) { return std::isdigit(c) != 0; });
  if (!digits || (text.size() == 20 && text > "18446744073709551615"))
    core::fail(what, " '", text, "': expected an integer 0 .. 18446744073709551615");
  return std::stoull(text);
}

mcl::MotionConfig parse_odometry_noise(const std::string& text) {
  const auto n = core::parse_number_list(text, "--odometry-noise", 4, 4);
  mcl::MotionConfig m = replay::default_odometry_noise();
  m.alpha1 = n[0];
  m.alpha2 = n[1];
  m.alpha3 = n[2];
  m.alpha4 = n[3];
  return m;
}

}  // namespace floorcast::app

#pragma once
// The MCL configuration options replay and calibrate-sensor share: --config FILE, --set
// section.key=value (repeatable), --print-config (docs/mcl.md).
#include <CLI/CLI.hpp>
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include "floorcast/logs/log.hpp"
#include "floorcast/mcl/config.hpp"

namespace floorcast::app {

struct ConfigOptions {
  std::string file;
  std::vector<std::string> sets;
  bool print = false;
  // The file (or the defaults), the overrides applied in order, validated.
  mcl::MclConfig build() const;
};

void add_config_options(CLI::App& cmd, ConfigOptions& options);

// --max-log-mib for the commands that read a log (replay, eval, calibrate-sensor).
struct LogOptions {
  std::uint64_t max_mib = logs::kDefaultMaxLogBytes >> 20;
  // The cap in bytes; throws naming `command` when --max-log-mib is out of 1 .. 65536.
  std::uint64_t max_bytes(std::string_view command) const;
  // Reads the log under the cap; a note on its time order (logs::time_order_note) goes to
  // stderr once, prefixed "floorcast COMMAND: note: ".
  logs::Log read(const std::string& path, std::string_view command) const;
};

void add_log_options(CLI::App& cmd, LogOptions& options);

// --odometry-noise a1,a2,a3,a4 (replay, noisy-log): the synthetic odometry's noise,
// replay::default_odometry_noise() with these alphas; validated by the caller's use.
inline constexpr const char* kDefaultOdometryNoise = "0.02,0.002,0.01,0.001";
mcl::MotionConfig parse_odometry_noise(const std::string& text);

// --odometry-seed (replay, noisy-log): an unsigned 64-bit seed, read from its text (an
// unsigned option of CLI11 wraps "-1" to 2^64 - 1 without a word).
std::uint64_t parse_seed(const std::string& text, std::string_view what);

}  // namespace floorcast::app

#pragma once
// The MCL configuration options replay and calibrate-sensor share: --config FILE, --set
// section.key=value (repeatable), --print-config (docs/mcl.md).
#include <CLI/CLI.hpp>
#include <string>
#include <vector>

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

}  // namespace floorcast::app

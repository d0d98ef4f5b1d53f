#include "config_options.hpp"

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

}  // namespace floorcast::app

#pragma once
// The `floorcast` command line (the runtime's; README "Usage"): one subcommand per file in
// runtime/app/, each added to the CLI11 app by its add_*_command(CLI::App&) (commands.hpp).
// main() only forwards here.
namespace floorcast::app {

// Parses and runs one subcommand. Returns the exit code: 0 on success, CLI11's code for a
// usage error (with its message), 1 for an error while working ("floorcast: message" on
// stderr, one line).
int run_cli(int argc, const char* const* argv);

}  // namespace floorcast::app

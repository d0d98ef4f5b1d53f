#pragma once
// The map-tools command line (docs/map-preparation.md), as a library function so tests run it
// in-process. main() only forwards argv; each subcommand has its own file (src/*_command.cpp)
// that parses options and calls the jobs (floorcast/maptools/jobs.hpp).
#include <ostream>

namespace floorcast::maptools {

// Returns the exit code: 0 on success, 1 on any error (printed as "map-tools: message" to err),
// CLI11's code for a usage error (printed by CLI11 to err; --help and --version to out).
int run_cli(int argc, const char* const* argv, std::ostream& out, std::ostream& err);

}  // namespace floorcast::maptools

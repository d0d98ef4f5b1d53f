#pragma once
// The raycast-gen command line (docs/raycast.md#command-line), as a library function so tests
// run it in-process. main() only forwards argv and whether stderr is a terminal.
#include <ostream>

namespace floorcast::raycast {

// Returns the exit code: 0 on success, 1 on any error (printed as "raycast-gen: message" to
// err). Progress (percent, Mrays/s, ETA) goes to err only when err_is_terminal.
int run_cli(int argc, const char* const* argv, std::ostream& out, std::ostream& err,
            bool err_is_terminal);

}  // namespace floorcast::raycast

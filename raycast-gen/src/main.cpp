// raycast-gen: builds, verifies and plots ray tables (docs/raycast.md). All logic is in
// floorcast::raycast; this only forwards.
#include <unistd.h>

#include <iostream>

#include "floorcast/core/atomic_file.hpp"
#include "floorcast/raycast/cli.hpp"

int main(int argc, char** argv) {
  // SIGINT/SIGTERM/SIGHUP remove the half-written rays.h5.tmp.* before the process ends.
  floorcast::core::install_temporary_cleanup();
  return floorcast::raycast::run_cli(argc, argv, std::cout, std::cerr, isatty(STDERR_FILENO) == 1);
}

// raycast-gen: builds, verifies and plots ray tables (docs/raycast.md). All logic is in
// floorcast::raycast; this only forwards.
#include <unistd.h>

#include <iostream>

#include "floorcast/raycast/cli.hpp"

int main(int argc, char** argv) {
  return floorcast::raycast::run_cli(argc, argv, std::cout, std::cerr, isatty(STDERR_FILENO) == 1);
}

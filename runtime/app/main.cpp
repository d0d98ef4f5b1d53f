// floorcast: the runtime's command line (README "Usage"). All logic is in floorcast::app and
// the libraries below it; this only forwards.
#include "floorcast/app/cli.hpp"

int main(int argc, char** argv) { return floorcast::app::run_cli(argc, argv); }

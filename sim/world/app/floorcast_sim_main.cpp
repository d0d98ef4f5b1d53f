// floorcast-sim: the world simulator (docs/simulator.md). Thin: floorcast::sim_world::run_cli.
#include "floorcast/sim_world/simulator.hpp"

int main(int argc, char** argv) { return floorcast::sim_world::run_cli(argc, argv); }

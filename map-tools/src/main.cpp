// map-tools: CAD prints -> occupancy grids, polyline CSVs -> navigation meshes, artifact info.
// All logic is in floorcast::maptools; this only forwards.
#include <iostream>

#include "floorcast/maptools/cli.hpp"
#include "floorcast/maptools/huge_pages.hpp"

int main(int argc, char** argv) {
  floorcast::maptools::use_huge_pages_for_images();
  return floorcast::maptools::run_cli(argc, argv, std::cout, std::cerr);
}

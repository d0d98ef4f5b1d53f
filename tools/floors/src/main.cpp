// floors-tool: what `make floors` asks of building.yaml and of the artifacts (pipeline/floors.mk).
//   floors-tool plan --building data/building.yaml --out build/floors
//   floors-tool stats --dir build/floors/03
#include <CLI/CLI.hpp>
#include <iostream>

#include "floors.hpp"

int main(int argc, char** argv) {
  using namespace floorcast;
  CLI::App app{"floors-tool: building.yaml and artifact queries for make floors"};
  app.require_subcommand(1);
  std::string building, out, dir;
  auto* plan = app.add_subcommand("plan", "write OUT/.plan.mk and OUT/NN/module.params");
  plan->add_option("--building", building, "building manifest")->required();
  plan->add_option("--out", out, "floors directory")->required();
  auto* stats = app.add_subcommand("stats", "print a module's summary figures");
  stats->add_option("--dir", dir, "a module's floors directory")->required();
  CLI11_PARSE(app, argc, argv);
  try {
    if (*plan) {
      floors::write_plan(building, out);
    } else {
      std::cout << floors::format_stats(floors::read_stats(dir)) << "\n";
    }
  } catch (const std::exception& e) {
    std::cerr << "floors-tool: " << e.what() << "\n";
    return 1;
  }
  return 0;
}

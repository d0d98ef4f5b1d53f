// campus-gen: draws the campus's "CAD exports" (prints, polyline CSVs), building.yaml and the
// runtime's sound cues, deterministically. Nothing in the pipeline runs it: its outputs are
// committed under data/ like real exports (docs/campus.md).
#include <CLI/CLI.hpp>
#include <cstdint>
#include <iostream>

#include "exports.hpp"
#include "floorcast/core/error.hpp"

int main(int argc, char** argv) {
  using namespace floorcast;
  CLI::App app{"campus-gen: the deterministic campus generator (docs/campus.md)"};
  std::string layout = "campus", out, sounds, overview;
  std::uint64_t seed = 2026;
  app.add_option(
         "--layout", layout,
         "campus (15 modules), tiny (2 rooms, the pipeline tests' fixture) or lift (3 rooms on\n"
         "two floors with a door and a lift, the robot tests' fixture)")
      ->check(CLI::IsMember({"campus", "tiny", "lift"}));
  app.add_option("--out", out, "directory for building.yaml and modules/NN/")->required();
  app.add_option("--seed", seed, "seed of the print's stray marks and corner gaps");
  app.add_option("--sounds", sounds, "also write the runtime's sound cues (*.wav) here");
  bool architect = false;
  app.add_flag("--architect-prints", architect,
               "also write modules/NN/architect.png: every layer in its own colour (walls, doors,\n"
               "furniture, labels, dimensions), as an architect hands a plan over");
  bool wall_colour_doors = false;
  app.add_flag("--wall-colour-doors", wall_colour_doors,
               "with --architect-prints, also write modules/NN/architect-doors.png: the doors'\n"
               "leaves and swing arcs in the wall colour (test material of grid --open-doors)");
  app.add_option("--overview", overview, "also write an overview PNG of every floor here");
  CLI11_PARSE(app, argc, argv);
  try {
    const campus::CampusDesign c = layout == "campus" ? campus::make_campus()
                                   : layout == "tiny" ? campus::make_tiny()
                                                      : campus::make_lift();
    campus::write_campus(c, out, seed, architect || wall_colour_doors, wall_colour_doors);
    if (!sounds.empty()) campus::write_sounds(sounds);
    if (!overview.empty()) campus::write_overview(c, overview);
    std::cout << "campus-gen: wrote " << c.modules.size() << " modules and " << c.portals.size()
              << " portals to " << out << "\n";
  } catch (const std::exception& e) {
    std::cerr << "campus-gen: " << e.what() << "\n";
    return 1;
  }
  return 0;
}

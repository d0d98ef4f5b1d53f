// floorcast score --truth truth.csv --estimate estimate.csv [--telemetry T.csv] [--events E.csv]
//                 [--sim-events S.csv] (--bundle DIR | --floors DIR --building FILE) --out DIR
// Thin: reads the files (floorcast::report), scores the run against the simulator's truth,
// writes DIR/summary.json and DIR/traj-NN.png per module, prints the summary as a table.
// docs/formats.md#scores.
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <memory>
#include <set>
#include <string>

#include "commands.hpp"
#include "floorcast/artifacts/occupancy_grid.hpp"
#include "floorcast/bundle/bundle.hpp"
#include "floorcast/core/atomic_file.hpp"
#include "floorcast/core/error.hpp"
#include "floorcast/core/file_io.hpp"
#include "floorcast/manifest/building.hpp"
#include "floorcast/report/score.hpp"

namespace fc = floorcast;
namespace fs = std::filesystem;

void floorcast::app::add_score_command(CLI::App& app) {
  struct Options {
    std::string truth, estimate, telemetry, events, sim_events, bundle, floors, building, out;
  };
  auto o = std::make_shared<Options>();
  auto* cmd = app.add_subcommand("score", "score a run against the simulator's truth");
  cmd->add_option("--truth", o->truth, "floorcast-sim's truth.csv (t,module,x,y,theta)")
      ->required();
  cmd->add_option("--estimate", o->estimate, "floorcast run's estimate.csv (t,module,x,y,theta)")
      ->required();
  cmd->add_option("--telemetry", o->telemetry, "floorcast run's telemetry CSV (cycle times)");
  cmd->add_option("--events", o->events, "floorcast run's events.csv (arrived, lost, ...)");
  cmd->add_option("--sim-events", o->sim_events, "floorcast-sim's events.csv (bumps)");
  auto* bundle = cmd->add_option("--bundle", o->bundle, "a `make bundle` directory");
  auto* floors = cmd->add_option("--floors", o->floors, "the modules' artifacts (build/floors)");
  auto* building = cmd->add_option("--building", o->building, "the building manifest");
  bundle->excludes(floors)->excludes(building);
  floors->needs(building);
  building->needs(floors);
  cmd->add_option("--out", o->out, "directory for summary.json and traj-NN.png")->required();
  cmd->callback([o] {
    if (o->bundle.empty() && o->floors.empty())
      fc::core::fail("score: give --bundle DIR or --floors DIR --building FILE");
    fs::path floors_dir = o->floors, building_file = o->building;
    if (!o->bundle.empty()) {
      fc::bundle::verify_bundle(o->bundle, fc::bundle::Depth::Structure);
      floors_dir = fs::path(o->bundle) / "floors";
      building_file = fs::path(o->bundle) / "data" / "building.yaml";
    }
    const auto b = fc::manifest::load_building(building_file);
    std::set<int> known;
    for (const auto& m : b.modules) known.insert(m.id);

    fc::report::ScoreInputs in;
    in.truth = fc::report::read_truth(o->truth);
    in.estimate = fc::report::read_estimate(o->estimate);
    if (!o->telemetry.empty()) in.telemetry = fc::report::read_telemetry(o->telemetry);
    if (!o->events.empty()) in.events = fc::report::read_events(o->events);
    if (!o->sim_events.empty()) in.sim_events = fc::report::read_events(o->sim_events);
    const auto score = fc::report::score_run(in);
    for (const int m : score.modules)
      if (!known.count(m))
        fc::core::fail("score: module ", m, " of the truth or estimate is not in ",
                       building_file.string());

    for (const std::string& input :
         {o->truth, o->estimate, o->telemetry, o->events, o->sim_events, building_file.string()})
      if (!input.empty())
        fc::core::refuse_output_over_input(fs::path(o->out) / "summary.json", "--out", {input});
    std::error_code ec;
    fs::create_directories(o->out, ec);
    if (ec) fc::core::fail("score: cannot create ", o->out, ": ", ec.message());
    fc::core::write_file_atomically(fs::path(o->out) / "summary.json",
                                    fc::report::summary_json(score));
    fc::report::print_score(std::cout, score);
    for (const int m : score.modules) {
      char nn[16];
      std::snprintf(nn, sizeof nn, "%02d", m);
      const auto grid = fc::artifacts::read_grid_file(floors_dir / nn / "grid.h5");
      const fs::path png = fs::path(o->out) / (std::string("traj-") + nn + ".png");
      fc::report::plot_trajectories(grid.grid, m, in.truth, in.estimate, png);
      std::cout << "wrote " << png.string() << "\n";
    }
    std::cout << "wrote " << (fs::path(o->out) / "summary.json").string() << "\n";
  });
}

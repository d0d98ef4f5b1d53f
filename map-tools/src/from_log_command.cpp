// `map-tools from-log`: a log's scans rendered at its reference poses into a grid, so a real log
// yields its own map. The renderer is floorcast::logs::render_scans; the run and its outputs are
// run_from_log_job's (the same files as `grid` writes); this file only parses options.
#include <memory>

#include "cli_util.hpp"
#include "commands.hpp"
#include "floorcast/core/parse.hpp"
#include "floorcast/core/units.hpp"
#include "floorcast/maptools/jobs.hpp"

namespace floorcast::maptools {
namespace {

struct FromLogArgs {
  std::string log, out, res = "0.05", max_range = "81.83", margin = "0.5", mount;
  double occupied_ratio = 0.25;
  int module = -1;
};

}  // namespace

void add_from_log_command(CLI::App& app, std::ostream& out) {
  auto* cmd = app.add_subcommand(
      "from-log",
      "a log's scans at its reference poses -> DIR/grid.h5, grid.pgm, grid.yaml, preview.png");
  auto a = std::make_shared<FromLogArgs>();
  cmd->add_option("LOG", a->log, "CARMEN or floorcast log with reference poses (.gz accepted)")
      ->required();
  cmd->add_option("--out", a->out, "output directory")->required();
  cmd->add_option("--res", a->res, "cell size (5cm, 0.05)")->capture_default_str();
  cmd->add_option("--max-range", a->max_range, "readings at or beyond this are no-returns")
      ->capture_default_str();
  cmd->add_option("--margin", a->margin, "unknown border around the scanned area")
      ->capture_default_str();
  cmd->add_option("--occupied-ratio", a->occupied_ratio,
                  "occupied when hits >= ratio * (hits + pass-throughs)")
      ->capture_default_str();
  cmd->add_option("--mount", a->mount,
                  "LIDAR pose on the robot x,y,yaw (m, m, rad unless suffixed: 10cm,0,180deg)");
  cmd->add_option("--module", a->module, "building module id to record");
  cmd->callback([a, &out] {
    cli::guarded("from-log", {a->log}, [&] {
      FromLogJob job;
      job.log = a->log;
      job.out_dir = a->out;
      job.resolution_m = core::parse_length_m(a->res, "--res");
      job.max_range_m = core::parse_length_m(a->max_range, "--max-range");
      job.margin_m = core::parse_length_m(a->margin, "--margin");
      job.occupied_ratio = a->occupied_ratio;
      if (!a->mount.empty()) job.mount = core::parse_pose(a->mount, "--mount");
      job.module = a->module;
      out << run_from_log_job(job) << "\n";
    });
  });
}

}  // namespace floorcast::maptools

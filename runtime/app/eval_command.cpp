// `floorcast eval`: a track against a reference (another track.csv, or a log's reference poses).
#include <CLI/CLI.hpp>
#include <iostream>
#include <memory>
#include <string>

#include "commands.hpp"
#include "config_options.hpp"
#include "floorcast/core/error.hpp"
#include "floorcast/core/units.hpp"
#include "floorcast/logs/log.hpp"
#include "floorcast/logs/track.hpp"
#include "floorcast/replay/replay.hpp"

namespace floorcast::app {
namespace {

struct EvalArgs {
  std::string track, reference;
  LogOptions log_options;
  logs::EvalOptions options;
  double max_dt_s = core::to_seconds(logs::EvalOptions{}.max_dt);
  // Lengths and angles with optional units (docs/conventions.md); bare: metres, radians.
  std::string converged_position = "0.3m", converged_heading = "10deg", lost_position = "1m";
};

void run_eval(EvalArgs a) {
  // Checked in seconds before it becomes a Duration (a NaN has no Duration); then every option
  // against its range: a window of -1 or NaN matched nothing and printed a perfect 0 RMSE.
  logs::kMaxDt.check(a.max_dt_s, "eval: --max-dt");
  a.options.max_dt = core::seconds(a.max_dt_s);
  a.options.converged_position_m =
      core::parse_length_m(a.converged_position, "eval: --converged-position");
  a.options.converged_heading_rad =
      core::parse_angle_rad(a.converged_heading, "eval: --converged-heading");
  a.options.lost_position_m = core::parse_length_m(a.lost_position, "eval: --lost-position");
  a.options.validate();
  const auto track = logs::read_track_file(a.track);
  const std::string& r = a.reference;
  const bool csv = r.size() >= 4 && r.substr(r.size() - 4) == ".csv";
  const auto ref =
      csv ? logs::read_track_file(r) : replay::reference_track(a.log_options.read(r, "eval"));
  if (ref.empty()) core::fail("eval: ", r, " has no reference poses");
  const logs::EvalResult result = logs::evaluate_track(track, ref, a.options);
  logs::print_eval(std::cout, result);
  if (result.evaluated == 0)
    core::fail("eval: nothing to score: ",
               result.rows == 0      ? core::str_cat(a.track, " has no rows, only its header")
               : result.matched == 0 ? core::str_cat("no track row matches a reference row within ",
                                                     a.max_dt_s, " s (--max-dt)")
                                     : std::string("the track never converged to the reference"),
               " (", result.matched, " of ", result.rows, " rows matched)");
}

}  // namespace

void add_eval_command(CLI::App& app) {
  auto* cmd = app.add_subcommand("eval", "compare track.csv with a reference");
  auto a = std::make_shared<EvalArgs>();
  logs::EvalOptions& eo = a->options;
  cmd->add_option("track", a->track, "track.csv")->required();
  cmd->add_option("--reference", a->reference, "reference: track.csv or a log with reference poses")
      ->required();
  add_log_options(*cmd, a->log_options);
  cmd->add_option("--max-dt", a->max_dt_s, "match rows within this time (s)")
      ->capture_default_str();
  cmd->add_option("--converged-position", a->converged_position,
                  "convergence: position error below (m unless suffixed)")
      ->capture_default_str();
  cmd->add_option("--converged-heading", a->converged_heading,
                  "convergence: heading error below (rad unless suffixed)")
      ->capture_default_str();
  cmd->add_option("--converged-hold", eo.converged_hold,
                  "convergence: for this many consecutive rows")
      ->capture_default_str();
  cmd->add_option("--lost-position", a->lost_position,
                  "after convergence, lost when error above (m unless suffixed)")
      ->capture_default_str();
  cmd->callback([a] { run_eval(*a); });
}

}  // namespace floorcast::app

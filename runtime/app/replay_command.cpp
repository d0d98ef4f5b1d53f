// `floorcast replay`: a log through the robot loop (runtime/robot over runtime/replay's
// log-backed sources), the track written to track.csv.
#include <sys/resource.h>

#include <CLI/CLI.hpp>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <memory>
#include <string>
#include <vector>

#include "commands.hpp"
#include "config_options.hpp"
#include "floorcast/artifacts/ray_table.hpp"
#include "floorcast/bundle/bundle.hpp"
#include "floorcast/core/error.hpp"
#include "floorcast/core/file_io.hpp"
#include "floorcast/core/parse.hpp"
#include "floorcast/logs/log.hpp"
#include "floorcast/logs/track.hpp"
#include "floorcast/picture/picture.hpp"
#include "floorcast/replay/replay.hpp"
#include "floorcast/replay/replay_picture.hpp"

namespace floorcast::app {
namespace {

struct ReplayArgs {
  ConfigOptions config;
  LogOptions log_options;
  std::string rays, log, out, initial, bundle, png, snapshots;
  bool health_columns = false;
  std::string sigma = "0.1,0.1,3deg", odometry = "log", odometry_noise = kDefaultOdometryNoise;
  bool global = false;
  std::string odometry_seed = "7";
  std::size_t first_scan = 0, max_scans = 0;
};

// getrusage's ru_maxrss: KiB on Linux.
double peak_rss_mib() {
  rusage u{};
  if (getrusage(RUSAGE_SELF, &u) != 0) return 0.0;
  return double(u.ru_maxrss) / 1024.0;
}

void run_replay(const ReplayArgs& a) {
  replay::ReplayOptions o;
  o.config = a.config.build();
  if (a.config.print) {
    // With a table (and a log), the values that come from the data are shown resolved and
    // marked: sensor.max_range_m = 0 is the table's max range, a mount left at 0 the log's.
    if (!a.rays.empty() && a.bundle.empty()) {
      const auto table = artifacts::RayTable::open(a.rays);
      const bool from_table = o.config.sensor.max_range_m == 0;
      mcl::MclConfig c = o.config.for_table(table.view().max_range_m());
      std::vector<std::string> notes;
      if (from_table) notes.push_back("# sensor.max_range_m: from the table " + a.rays);
      if (!a.log.empty()) {
        const auto log = a.log_options.read(a.log, "replay");
        const replay::MountFromLog m = replay::derive_mount(log);
        const bool unset =
            c.sensor.mount_x_m == 0 && c.sensor.mount_y_m == 0 && c.sensor.mount_yaw_rad == 0;
        if (unset && m.rigid) {
          c.sensor.mount_x_m = m.offset.x;
          c.sensor.mount_y_m = m.offset.y;
          c.sensor.mount_yaw_rad = m.offset.theta;
          notes.push_back("# sensor.mount_x_m, mount_y_m, mount_yaw_deg: from the log " + a.log +
                          ": " + m.describe());
        } else {
          notes.push_back("# sensor.mount_*: configured; the log " + a.log + ": " + m.describe());
          if (const std::string w = replay::mount_contradiction(m, c.sensor); !w.empty())
            notes.push_back("# warning: " + w);
        }
        notes.push_back("# beam bearings: from the log's scans: " +
                        replay::beam_layout(log).describe());
      }
      std::cout << mcl::config_to_yaml(c);
      for (const auto& n : notes) std::cout << n << "\n";
    } else {
      std::cout << mcl::config_to_yaml(o.config);
    }
    return;
  }
  if (a.rays.empty() || a.log.empty() || a.out.empty())
    core::fail("replay: --rays, --log and --out are required");
  o.global = a.global;
  if (!a.initial.empty()) o.initial = core::parse_pose(a.initial, "--initial");
  const core::PoseSigma s = core::parse_pose_sigma(a.sigma, "--initial-sigma");
  o.initial_sigma = {s.x_m, s.y_m, s.theta_rad};
  o.odometry =
      a.odometry == "reference" ? replay::OdometrySource::Reference : replay::OdometrySource::Log;
  o.odometry_noise = parse_odometry_noise(a.odometry_noise);
  o.odometry_seed = parse_seed(a.odometry_seed, "replay: --odometry-seed");
  o.first_scan = a.first_scan;
  o.max_scans = a.max_scans;
  if (!a.snapshots.empty()) {
    if (a.png.empty()) core::fail("replay: --snapshots draws into --png; give --png too");
    for (const double scan : core::parse_number_list(a.snapshots, "--snapshots", 1, 64)) {
      if (!(scan >= 0 && scan == std::floor(scan) && scan < 1e12))
        core::fail("replay: --snapshots: ", scan, " is not a scan index");
      o.snapshot_scans.push_back(std::size_t(scan));
    }
  }
  std::filesystem::path table_path = a.rays;
  if (!a.bundle.empty()) {
    // The runtime refuses a bundle whose files don't match its manifest: the structure
    // always, and the SHA-256 of the table it is about to map.
    bundle::verify_bundle(a.bundle, bundle::Depth::Structure);
    bundle::verify_listed_file(a.bundle, bundle::read_manifest(a.bundle), a.rays);
    bundle::verify_table_against_grid(a.bundle, a.rays, bundle::Depth::Structure);
    table_path = std::filesystem::path(a.bundle) / a.rays;
  }
  // The track must not replace what it was computed from (replay --log X --out X).
  core::refuse_output_over_input(a.out, "--out", {a.log, table_path, a.config.file});
  if (!a.png.empty()) {
    core::refuse_output_over_input(a.png, "--png", {a.log, table_path, a.config.file, a.out});
    if (std::filesystem::path(a.png).extension() != ".png")
      core::fail("replay: --png ", a.png, ": expected a .png name");
  }
  o.validate();  // before the table and the log are read
  const auto table = artifacts::RayTable::open(table_path);
  const auto log = a.log_options.read(a.log, "replay");
  // Every block's CRC and range check up front, not on first touch inside the updates: a
  // replay sweeps most of the map anyway (a global start all of it at the first update), and
  // the first-touch checks were 90 % of the loop's instructions on the Intel log (callgrind,
  // docs/performance.md), so the time per update measured the table's integrity check. Said
  // after the run: an error stays the one line of stderr.
  // Not for a table larger than this machine should hold for the run (the 300 m map's 24.7 GiB:
  // reading it all would make the whole table resident): there the blocks are verified on
  // first touch as the runtime does.
  constexpr std::size_t kVerifyUpFrontBytes = std::size_t{2} << 30;
  const bool up_front = table.meta().table_bytes() <= kVerifyUpFrontBytes;
  const auto t0 = std::chrono::steady_clock::now();
  if (up_front) table.verify_all();
  const double verify_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  const auto res = replay::replay_log(log, table.view(), o);
  logs::write_track_file(
      a.out, res.track,
      a.health_columns ? logs::TrackColumns::WithHealth : logs::TrackColumns::Pose);
  if (up_front)
    std::fprintf(stderr, "floorcast replay: %zu table blocks verified in %.2f s\n",
                 table.block_count(), verify_s);
  else
    std::fprintf(stderr,
                 "floorcast replay: %zu of %zu table blocks verified on first touch (table over "
                 "2 GiB)\n",
                 table.verified_block_count(), table.block_count());
  std::fprintf(stderr, "floorcast replay: LIDAR mount: %s%s\n", res.mount.describe().c_str(),
               res.mount_derived ? " (used)" : "");
  std::fprintf(
      stderr,
      "floorcast replay: %.0f %% of %zu readings of the first %zu scans agree with the table\n",
      100.0 * res.agreement.share(), res.agreement.readings, res.agreement.scans);
  for (const auto& w : res.warnings) std::fprintf(stderr, "floorcast replay: %s\n", w.c_str());
  if (o.global) std::fputs(replay::describe_convergence(res).c_str(), stderr);
  if (!a.png.empty()) {
    picture::write_png(replay::draw_replay(table.view(), res, replay::reference_track(log)), a.png);
    std::fprintf(stderr, "floorcast replay: picture -> %s\n", a.png.c_str());
  }
  const mcl::UpdateCounts& counts = res.counts;
  std::fprintf(
      stderr,
      "floorcast replay: %zu scans: %zu updated, %zu gated (too little motion), %zu "
      "without a usable beam, %zu with weights reset; %.1f us per update (%.1f us CPU) -> %s\n",
      res.track.size(), counts.updated, counts.gated, counts.no_usable_beam, counts.weights_reset,
      res.mean_update_us, res.mean_cpu_us, a.out.c_str());
  // The table is mapped: its pages count once read, so this is what the run needed of it.
  std::fprintf(stderr, "floorcast replay: peak RSS %.1f MiB\n", peak_rss_mib());
}

}  // namespace

void add_replay_command(CLI::App& app) {
  auto* cmd = app.add_subcommand("replay", "run a log through the filter and write track.csv");
  auto a = std::make_shared<ReplayArgs>();
  add_config_options(*cmd, a->config);
  add_log_options(*cmd, a->log_options);
  cmd->add_option("--rays", a->rays,
                  "ray table (rays.h5); with --bundle, a path inside the bundle");
  cmd->add_option("--bundle", a->bundle,
                  "deployed bundle: verify it (docs/deployment.md) and the table's SHA-256 first");
  cmd->add_option("--log", a->log, "CARMEN or floorcast log (.gz accepted)");
  cmd->add_option("--out", a->out, "track.csv to write (t,x,y,theta per scan)");
  auto* initial =
      cmd->add_option("--initial", a->initial,
                      "initial pose x,y,theta (bare numbers: m, m, rad; or 2m,150cm,90deg)");
  cmd->add_flag("--global", a->global, "global localization (uniform over free cells)")
      ->excludes(initial);
  cmd->add_option("--initial-sigma", a->sigma,
                  "initial standard deviations x,y,theta (m, m, rad unless suffixed)")
      ->capture_default_str();
  cmd->add_option("--odometry", a->odometry,
                  "log | reference (reference increments + motion noise)")
      ->capture_default_str()
      ->check(CLI::IsMember({"log", "reference"}));
  cmd->add_option("--odometry-noise", a->odometry_noise, "alpha1..4 for --odometry reference")
      ->capture_default_str();
  cmd->add_option("--odometry-seed", a->odometry_seed, "seed of the synthetic odometry noise")
      ->capture_default_str();
  cmd->add_option("--png", a->png,
                  "draw the map, the estimate, the reference and the --snapshots clouds here");
  cmd->add_option("--snapshots", a->snapshots,
                  "with --png: draw the particle cloud after these scans (log indices: 0,50,200)");
  cmd->add_flag("--covariance", a->health_columns,
                "track.csv with cov_xx,cov_xy,cov_yy,cov_thth,lost columns (docs/formats.md)");
  cmd->add_option("--first-scan", a->first_scan, "first scan to replay")->capture_default_str();
  cmd->add_option("--max-scans", a->max_scans, "replay at most this many scans (0: all)")
      ->capture_default_str();
  cmd->callback([a] { run_replay(*a); });
}

}  // namespace floorcast::app

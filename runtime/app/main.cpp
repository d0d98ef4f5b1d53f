// floorcast: the runtime's command line. Thin: parses options, calls floorcast::replay /
// floorcast::logs / floorcast::mcl, prints results. Errors: "floorcast: message", exit 1.
#include <CLI/CLI.hpp>
#include <cmath>
#include <filesystem>
#include <cstdio>
#include <iostream>
#include <numbers>
#include <sstream>
#include <string>
#include <vector>

#include "floorcast/artifacts/ray_table.hpp"
#include "floorcast/bundle/bundle.hpp"
#include "floorcast/core/atomic_file.hpp"
#include "floorcast/core/error.hpp"
#include "floorcast/core/version.hpp"
#include "floorcast/logs/log.hpp"
#include "floorcast/logs/track.hpp"
#include "floorcast/mcl/config.hpp"
#include "floorcast/replay/replay.hpp"
#include "plan_command.hpp"

namespace fc = floorcast;

namespace {

constexpr double kDeg = std::numbers::pi / 180.0;

std::vector<double> parse_numbers(const std::string& text, std::size_t n, const char* what) {
  std::vector<double> v;
  std::stringstream ss(text);
  std::string item;
  while (std::getline(ss, item, ',')) {
    try {
      std::size_t used = 0;
      v.push_back(std::stod(item, &used));
      if (used != item.size() || !std::isfinite(v.back())) throw std::invalid_argument(item);
    } catch (const std::exception&) {
      fc::fail(what, ": '", item, "' is not a number");
    }
  }
  if (v.size() != n) fc::fail(what, ": '", text, "': expected ", n, " comma-separated numbers");
  return v;
}

struct ConfigOptions {
  std::string file;
  std::vector<std::string> sets;
  bool print = false;
  fc::mcl::MclConfig build() const {
    fc::mcl::MclConfig c;
    if (!file.empty()) c = fc::mcl::load_config_file(file);
    for (const auto& s : sets) fc::mcl::apply_config_override(c, s);
    c.validate();
    return c;
  }
};

void add_config_options(CLI::App* cmd, ConfigOptions& o) {
  cmd->add_option("--config", o.file, "MCL configuration (YAML; docs/mcl.md)");
  cmd->add_option("--set", o.sets, "override one parameter: section.key=value (repeatable)");
  cmd->add_flag("--print-config", o.print, "print the effective configuration and exit");
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"floorcast runtime: Monte Carlo Localization over a ray table"};
  app.set_version_flag("--version", std::string("floorcast ") + fc::kVersion);
  app.require_subcommand(1);

  // replay
  auto* rp = app.add_subcommand("replay", "run a log through the filter and write track.csv");
  ConfigOptions rp_cfg;
  add_config_options(rp, rp_cfg);
  std::string rays, log_path, out, initial, sigma = "0.1,0.1,3", odometry = "log",
                                            odo_noise = "0.02,0.002,0.01,0.001";
  bool global = false;
  std::uint64_t odo_seed = 7;
  std::size_t max_scans = 0, first_scan = 0;
  std::string rp_bundle;
  rp->add_option("--rays", rays, "ray table (rays.h5); with --bundle, a path inside the bundle");
  rp->add_option("--bundle", rp_bundle,
                 "deployed bundle: verify it (docs/deployment.md) and the table's SHA-256 first");
  rp->add_option("--log", log_path, "CARMEN or floorcast log (.gz accepted)");
  rp->add_option("--out", out, "track.csv to write (t,x,y,theta per scan)");
  auto* init_opt = rp->add_option("--initial", initial, "initial pose x,y,theta (m, m, rad)");
  rp->add_flag("--global", global, "global localization (uniform over free cells)")
      ->excludes(init_opt);
  rp->add_option("--initial-sigma", sigma, "initial standard deviations x,y,theta (m, m, deg)")
      ->capture_default_str();
  rp->add_option("--odometry", odometry, "log | reference (reference increments + motion noise)")
      ->capture_default_str()
      ->check(CLI::IsMember({"log", "reference"}));
  rp->add_option("--odometry-noise", odo_noise, "alpha1..4 for --odometry reference")
      ->capture_default_str();
  rp->add_option("--odometry-seed", odo_seed, "seed of the synthetic odometry noise")
      ->capture_default_str();
  rp->add_option("--first-scan", first_scan, "first scan to replay")->capture_default_str();
  rp->add_option("--max-scans", max_scans, "replay at most this many scans (0: all)")
      ->capture_default_str();

  // eval
  auto* ev = app.add_subcommand("eval", "compare track.csv with a reference");
  std::string track_path, reference;
  fc::logs::EvalOptions eo;
  double conv_deg = eo.converged_heading_rad / kDeg;
  ev->add_option("track", track_path, "track.csv")->required();
  ev->add_option("--reference", reference, "reference: track.csv or a log with reference poses")
      ->required();
  ev->add_option("--max-dt", eo.max_dt_s, "match rows within this time (s)")->capture_default_str();
  ev->add_option("--converged-position", eo.converged_position_m,
                 "convergence: position error below (m)")
      ->capture_default_str();
  ev->add_option("--converged-heading", conv_deg, "convergence: heading error below (deg)")
      ->capture_default_str();
  ev->add_option("--converged-hold", eo.converged_hold,
                 "convergence: for this many consecutive rows")
      ->capture_default_str();
  ev->add_option("--lost-position", eo.lost_position_m,
                 "after convergence, lost when error above (m)")
      ->capture_default_str();

  // calibrate-sensor
  auto* cs = app.add_subcommand("calibrate-sensor",
                                "learn z_hit, z_short, z_max, z_rand, sigma_hit, lambda_short from "
                                "scans at known poses (Thrun et al. 2005, p. 160)");
  ConfigOptions cs_cfg;
  add_config_options(cs, cs_cfg);
  std::string cs_rays, cs_log, cs_out;
  std::size_t stride = 1;
  cs->add_option("--rays", cs_rays, "ray table (rays.h5)");
  cs->add_option("--log", cs_log, "log whose scans carry reference poses");
  cs->add_option("--stride", stride, "use every n-th scan")->capture_default_str();
  cs->add_option("--out", cs_out, "write the learnt parameters as a YAML config here");

  // verify-bundle
  auto* vb = app.add_subcommand("verify-bundle", "check a bundle against its MANIFEST.sha256");
  std::string vb_dir;
  bool vb_quick = false;
  vb->add_option("dir", vb_dir, "bundle directory")->required();
  vb->add_flag("--quick", vb_quick, "structure only: names, file kinds, presence (no SHA-256)");

  add_plan_command(app);

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e);
  }

  try {
    if (rp->parsed()) {
      fc::replay::ReplayOptions o;
      o.config = rp_cfg.build();
      if (rp_cfg.print) {
        std::cout << fc::mcl::config_to_yaml(o.config);
        return 0;
      }
      if (rays.empty() || log_path.empty() || out.empty())
        fc::fail("replay: --rays, --log and --out are required");
      o.global = global;
      if (!initial.empty()) {
        const auto v = parse_numbers(initial, 3, "--initial");
        o.initial = fc::Pose2{v[0], v[1], v[2]};
      }
      const auto s = parse_numbers(sigma, 3, "--initial-sigma");
      o.initial_sigma = {s[0], s[1], s[2] * kDeg};
      o.odometry = odometry == "reference" ? fc::replay::OdometrySource::Reference
                                           : fc::replay::OdometrySource::Log;
      const auto a = parse_numbers(odo_noise, 4, "--odometry-noise");
      o.odometry_noise.alpha1 = a[0];
      o.odometry_noise.alpha2 = a[1];
      o.odometry_noise.alpha3 = a[2];
      o.odometry_noise.alpha4 = a[3];
      o.odometry_seed = odo_seed;
      o.first_scan = first_scan;
      o.max_scans = max_scans;
      std::string table_path = rays;
      if (!rp_bundle.empty()) {
        // The runtime refuses a bundle whose files don't match its manifest: the structure
        // always, and the SHA-256 of the table it is about to map.
        fc::bundle::verify_bundle(rp_bundle, fc::bundle::Depth::Structure);
        fc::bundle::verify_listed_file(rp_bundle, fc::bundle::read_manifest(rp_bundle), rays);
        table_path = (std::filesystem::path(rp_bundle) / rays).string();
      }
      const auto table = fc::RayTable::open(table_path);
      const auto log = fc::logs::read_log_file(log_path);
      const auto res = fc::replay::replay_log(log, fc::replay::view_of(table), o);
      fc::logs::write_track_file(out, res.track);
      std::fprintf(stderr, "floorcast replay: %zu scans, %zu updates, %.1f us per update -> %s\n",
                   res.track.size(), res.updates, res.mean_update_us, out.c_str());
    } else if (vb->parsed()) {
      const auto r = fc::bundle::verify_bundle(
          vb_dir, vb_quick ? fc::bundle::Depth::Structure : fc::bundle::Depth::Full);
      std::printf("verify-bundle: %s: OK (%zu files, %.1f MiB%s)\n", vb_dir.c_str(), r.files,
                  double(r.bytes) / (1024.0 * 1024.0), vb_quick ? ", structure only" : "");
    } else if (ev->parsed()) {
      eo.converged_heading_rad = conv_deg * kDeg;
      const auto track = fc::logs::read_track_file(track_path);
      const bool csv = reference.size() >= 4 && reference.substr(reference.size() - 4) == ".csv";
      const auto ref = csv ? fc::logs::read_track_file(reference)
                           : fc::replay::reference_track(fc::logs::read_log_file(reference));
      if (ref.empty()) fc::fail("eval: ", reference, " has no reference poses");
      fc::logs::print_eval(std::cout, fc::logs::evaluate_track(track, ref, eo));
    } else if (cs->parsed()) {
      fc::mcl::MclConfig c = cs_cfg.build();
      if (cs_cfg.print) {
        std::cout << fc::mcl::config_to_yaml(c);
        return 0;
      }
      if (cs_rays.empty() || cs_log.empty())
        fc::fail("calibrate-sensor: --rays and --log are required");
      const auto table = fc::RayTable::open(cs_rays);
      const auto log = fc::logs::read_log_file(cs_log);
      const auto r =
          fc::replay::calibrate_sensor(log, fc::replay::view_of(table), c.sensor, stride);
      c.sensor = r.sensor;
      // The learnt mixture must be a valid configuration as it stands.
      c.validate();
      std::printf("readings: %zu\niterations: %d\nlog_likelihood: %.3f\n", r.readings, r.iterations,
                  r.log_likelihood);
      std::printf(
          "sensor.z_hit: %.6f\nsensor.z_short: %.6f\nsensor.z_max: %.6f\nsensor.z_rand: %.6f\n"
          "sensor.sigma_hit_m: %.6f\nsensor.lambda_short_per_m: %.6f\n",
          c.sensor.z_hit, c.sensor.z_short, c.sensor.z_max, c.sensor.z_rand, c.sensor.sigma_hit_m,
          c.sensor.lambda_short_per_m);
      if (!cs_out.empty()) fc::write_file_atomically(cs_out, fc::mcl::config_to_yaml(c));
    }
  } catch (const std::exception& e) {
    std::fprintf(stderr, "floorcast: %s\n", e.what());
    return 1;
  }
  return 0;
}

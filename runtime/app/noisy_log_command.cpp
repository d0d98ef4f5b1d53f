// `floorcast noisy-log`: a CARMEN log with the synthetic noisy odometry of `replay --odometry
// reference` in its scans' odometry fields (runtime/replay noisy_log.hpp), for a peer that
// reads odometry from the log (scripts/peer-mrpt.sh).
#include <CLI/CLI.hpp>
#include <cmath>
#include <cstdio>
#include <memory>
#include <numbers>
#include <string>

#include "commands.hpp"
#include "config_options.hpp"
#include "floorcast/core/error.hpp"
#include "floorcast/replay/noisy_log.hpp"

namespace floorcast::app {
namespace {

struct NoisyLogArgs {
  LogOptions log_options;
  std::string log, out, odometry_noise = kDefaultOdometryNoise;
  std::string odometry_seed = "7";
};

void run_noisy_log(const NoisyLogArgs& a) {
  replay::NoisyLogOptions o;
  o.noise = parse_odometry_noise(a.odometry_noise);
  o.seed = parse_seed(a.odometry_seed, "noisy-log: --odometry-seed");
  o.max_text_bytes = a.log_options.max_bytes("noisy-log");
  const replay::NoisyLogResult r = replay::write_noisy_log(a.log, a.out, o);
  std::fprintf(stderr,
               "floorcast noisy-log: %zu of %zu lines rewritten (the odometry of every scan), "
               "noise %s, seed %llu -> %s\n",
               r.scans, r.lines, a.odometry_noise.c_str(), static_cast<unsigned long long>(o.seed),
               a.out.c_str());
  // The input's rigid mount showed in the difference of its two poses; the noisy odometry
  // hides it, so a replay of the output would not derive it (replay --set restores it).
  const replay::MountFromLog& m = r.input_mount;
  if (m.rigid && (std::hypot(m.offset.x, m.offset.y) > replay::MountFromLog::kContradictPositionM ||
                  std::abs(m.offset.theta) > replay::MountFromLog::kContradictHeadingRad))
    std::fprintf(stderr,
                 "floorcast noisy-log: note: the input's LIDAR mount (%s) no longer shows in the "
                 "output; replay it with --set sensor.mount_x_m=%.4f --set sensor.mount_y_m=%.4f "
                 "--set sensor.mount_yaw_deg=%.3f\n",
                 m.describe().c_str(), m.offset.x, m.offset.y,
                 m.offset.theta * 180.0 / std::numbers::pi);
}

}  // namespace

void add_noisy_log_command(CLI::App& app) {
  auto* cmd = app.add_subcommand(
      "noisy-log",
      "write a CARMEN log whose scans carry replay --odometry reference's noisy odometry");
  auto a = std::make_shared<NoisyLogArgs>();
  add_log_options(*cmd, a->log_options);
  cmd->add_option("--log", a->log, "CARMEN log (.gz accepted)")->required();
  cmd->add_option("--out", a->out, "CARMEN log to write (plain text)")->required();
  cmd->add_option("--odometry-noise", a->odometry_noise,
                  "alpha1..4 of the synthetic odometry, as replay --odometry-noise")
      ->capture_default_str();
  cmd->add_option("--odometry-seed", a->odometry_seed, "seed of the noise, as replay's")
      ->capture_default_str();
  cmd->callback([a] { run_noisy_log(*a); });
}

}  // namespace floorcast::app

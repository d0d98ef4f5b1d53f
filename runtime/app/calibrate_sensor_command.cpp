// `floorcast calibrate-sensor`: the beam model's intrinsic parameters learnt from scans at
// known poses (Thrun et al. 2005, Table 6.2, p. 160).
#include <CLI/CLI.hpp>
#include <cstdio>
#include <iostream>
#include <memory>
#include <string>

#include "commands.hpp"
#include "config_options.hpp"
#include "floorcast/artifacts/ray_table.hpp"
#include "floorcast/core/atomic_file.hpp"
#include "floorcast/core/error.hpp"
#include "floorcast/core/file_io.hpp"
#include "floorcast/logs/log.hpp"
#include "floorcast/replay/replay.hpp"

namespace floorcast::app {
namespace {

struct CalibrateArgs {
  ConfigOptions config;
  LogOptions log_options;
  std::string rays, log, out;
  std::size_t stride = 1;
};

void run_calibrate(const CalibrateArgs& a) {
  mcl::MclConfig c = a.config.build();
  if (a.config.print) {
    std::cout << mcl::config_to_yaml(c);
    return;
  }
  if (a.rays.empty() || a.log.empty())
    core::fail("calibrate-sensor: --rays and --log are required");
  if (a.stride < 1) core::fail("calibrate-sensor: --stride ", a.stride, ": expected >= 1");
  if (!a.out.empty())
    core::refuse_output_over_input(a.out, "--out", {a.log, a.rays, a.config.file});
  const auto table = artifacts::RayTable::open(a.rays);
  const auto log = a.log_options.read(a.log, "calibrate-sensor");
  const auto r = replay::calibrate_sensor(log, table.view(), c.sensor, a.stride);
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
  if (!a.out.empty()) core::write_file_atomically(a.out, mcl::config_to_yaml(c));
}

}  // namespace

void add_calibrate_sensor_command(CLI::App& app) {
  auto* cmd = app.add_subcommand("calibrate-sensor",
                                 "learn z_hit, z_short, z_max, z_rand, sigma_hit, lambda_short "
                                 "from scans at known poses (Thrun et al. 2005, p. 160)");
  auto a = std::make_shared<CalibrateArgs>();
  add_config_options(*cmd, a->config);
  add_log_options(*cmd, a->log_options);
  cmd->add_option("--rays", a->rays, "ray table (rays.h5)");
  cmd->add_option("--log", a->log, "log whose scans carry reference poses");
  cmd->add_option("--stride", a->stride, "use every n-th scan")->capture_default_str();
  cmd->add_option("--out", a->out, "write the learnt parameters as a YAML config here");
  cmd->callback([a] { run_calibrate(*a); });
}

}  // namespace floorcast::app

// floorcast service [--config /etc/floorcast/robot.yaml] [--dry-run]
// What floorcast.service runs (issue 17, docs/deployment.md): reads robot.yaml (robot_yaml.hpp),
// prints the `floorcast run` command line it stands for (the first journal line of every start),
// and runs exactly that through `floorcast run`'s own parser and loop. So a service start and a
// hand-typed run cannot differ, and every refusal is `floorcast run`'s one line and exit 1.
#include <CLI/CLI.hpp>
#include <algorithm>
#include <cctype>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "commands.hpp"
#include "floorcast/core/error.hpp"
#include "robot_yaml.hpp"

namespace floorcast::app {
namespace {

struct ServiceOptions {
  std::string config = "/etc/floorcast/robot.yaml";
  bool dry_run = false;
};

// The argument as a shell would need it (for the printed line only; nothing is run by a shell).
std::string shell_word(const std::string& s) {
  const bool plain = !s.empty() && std::all_of(s.begin(), s.end(), [](char c) {
    return std::isalnum(static_cast<unsigned char>(c)) ||
           std::string_view("-_./:,=+@").find(c) != std::string_view::npos;
  });
  if (plain) return s;
  std::string q = "'";
  for (char c : s) q += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return q + "'";
}

void run_service(const ServiceOptions& o) {
  const RobotYaml robot = load_robot_yaml(o.config);
  std::error_code ec;
  const bool have_state = !robot.state.empty() && std::filesystem::exists(robot.state, ec);
  std::vector<std::string> args = run_arguments(robot, have_state);
  std::string line = "floorcast run";
  for (const auto& a : args) line += " " + shell_word(a);
  if (o.dry_run) {
    std::printf("%s\n", line.c_str());
    return;
  }
  std::fprintf(stderr, "floorcast service: %s: %s\n", o.config.c_str(), line.c_str());
  std::fflush(stderr);

  CLI::App app{"floorcast"};
  app.require_subcommand(1);
  add_run_command(app);
  args.insert(args.begin(), "run");
  std::reverse(args.begin(), args.end());  // CLI11 takes a vector last argument first
  try {
    app.parse(args);
  } catch (const CLI::ParseError& e) {
    core::fail(o.config, ": floorcast run refused the arguments it stands for: ", e.what());
  }
}

}  // namespace

void add_service_command(CLI::App& app) {
  auto o = std::make_shared<ServiceOptions>();
  auto* cmd = app.add_subcommand(
      "service", "run the robot with the options of robot.yaml (what floorcast.service runs)");
  cmd->add_option("--config", o->config, "the robot's options (docs/deployment.md)")
      ->capture_default_str();
  cmd->add_flag("--dry-run", o->dry_run,
                "check robot.yaml and print the floorcast run command line, run nothing");
  cmd->callback([o] { run_service(*o); });
}

}  // namespace floorcast::app

// `floorcast verify-bundle`: a deployed bundle against its MANIFEST.sha256 (docs/deployment.md).
#include <CLI/CLI.hpp>
#include <cstdio>
#include <memory>
#include <string>

#include "commands.hpp"
#include "floorcast/bundle/bundle.hpp"

namespace floorcast::app {

void add_verify_bundle_command(CLI::App& app) {
  auto* cmd = app.add_subcommand("verify-bundle", "check a bundle against its MANIFEST.sha256");
  struct Args {
    std::string dir;
    bool quick = false;
  };
  auto a = std::make_shared<Args>();
  cmd->add_option("dir", a->dir, "bundle directory")->required();
  cmd->add_flag("--quick", a->quick, "structure only: names, file kinds, presence (no SHA-256)");
  cmd->callback([a] {
    const auto r =
        bundle::verify_bundle(a->dir, a->quick ? bundle::Depth::Structure : bundle::Depth::Full);
    std::printf("verify-bundle: %s: OK (%zu files, %.1f MiB%s)\n", a->dir.c_str(), r.files,
                double(r.bytes) / (1024.0 * 1024.0), a->quick ? ", structure only" : "");
  });
}

}  // namespace floorcast::app

#pragma once
// The robot bundle's integrity check (docs/deployment.md "Verification"): the same rules as
// scripts/verify-bundle.sh, in C++, so the runtime itself refuses a bundle whose files do not
// match MANIFEST.sha256.
#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

namespace floorcast::bundle {

struct ManifestEntry {
  std::string sha256;  // 64 lower-case hex digits
  std::string path;    // relative to the bundle root
};

// Reads DIR/MANIFEST.sha256 (sha256sum format), refusing a malformed line, a path that leaves
// the bundle, a path listed twice, a manifest over 1 MiB or 100,000 lines, and a manifest that
// lacks bin/floorcast, data/building.yaml or BUNDLE.txt. Errors name the file and line.
std::vector<ManifestEntry> read_manifest(const std::filesystem::path& dir);

enum class Depth {
  Structure,  // the manifest's rules, only regular files, nothing unlisted, every file present
  Full,       // and every file's SHA-256
};

struct Report {
  std::size_t files = 0;
  std::uintmax_t bytes = 0;
};

// Throws floorcast::core::Error with the first problem found, naming the file. Full also checks
// every table (floors/NN/rays.h5) with verify_table_against_grid.
Report verify_bundle(const std::filesystem::path& dir, Depth depth);

// A table of the bundle against the grid beside it (floors/NN/grid.h5, required): the table's
// recorded grid_sha256 must be the grid's verified content hash (a table cast from another grid
// is refused, StaleArtifactError); with Depth::Full every block checksum is checked too
// (Structure leaves them to the first touch).
void verify_table_against_grid(const std::filesystem::path& dir, const std::string& rays_relative,
                               Depth depth);

// Checks one listed file's SHA-256 (e.g. the table the runtime is about to map).
void verify_listed_file(const std::filesystem::path& dir,
                        const std::vector<ManifestEntry>& manifest,
                        const std::string& relative_path);

}  // namespace floorcast::bundle

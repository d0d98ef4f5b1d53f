// libFuzzer target: the bundle manifest (bundle::read_manifest) on arbitrary text, then the full
// verification (structure and every file's SHA-256) and verify_listed_file for every entry, in
// a scratch bundle holding the three files a manifest must list (bin/floorcast,
// data/building.yaml, BUNDLE.txt). An accepted manifest has no path that leaves the bundle and
// no path twice. Refusals are floorcast::core::Error.
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <set>
#include <string>
#include <vector>

#include "floorcast/bundle/bundle.hpp"
#include "floorcast/core/error.hpp"
#include "fuzz_files.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace floorcast;
  // The seeds' hashes are of these contents (sha256sum of "floorcast\n" etc.).
  static const bool files = [] {
    fuzz::write_scratch("bundle/bin/floorcast", "floorcast\n");
    fuzz::write_scratch("bundle/data/building.yaml", "format_version: 1\n");
    fuzz::write_scratch("bundle/BUNDLE.txt", "bundle\n");
    return true;
  }();
  (void)files;
  const auto manifest = fuzz::write_scratch("bundle/MANIFEST.sha256", fuzz::as_text(data, size));
  const auto dir = manifest.parent_path();
  std::vector<bundle::ManifestEntry> entries;
  try {
    entries = bundle::read_manifest(dir);
  } catch (const core::Error&) {
    return 0;
  }
  std::set<std::string> paths;
  for (const auto& e : entries) {
    if (e.sha256.size() != 64 || e.path.empty() || e.path.front() == '/') std::abort();
    if (e.path == ".." || e.path.rfind("../", 0) == 0 || e.path.find("/../") != std::string::npos)
      std::abort();
    if (!paths.insert(e.path).second) std::abort();
  }
  try {
    bundle::verify_bundle(dir, bundle::Depth::Full);
  } catch (const core::Error&) {
  }
  for (const auto& e : entries) {
    try {
      bundle::verify_listed_file(dir, entries, e.path);
    } catch (const core::Error&) {
    }
  }
  return 0;
}

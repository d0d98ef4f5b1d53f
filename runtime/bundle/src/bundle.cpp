#include "floorcast/bundle/bundle.hpp"

#include <algorithm>
#include <set>
#include <sstream>

#include "floorcast/artifacts/occupancy_grid.hpp"
#include "floorcast/artifacts/ray_table.hpp"
#include "floorcast/core/error.hpp"
#include "floorcast/core/file_io.hpp"
#include "floorcast/core/sha256.hpp"

namespace floorcast::bundle {
namespace fs = std::filesystem;

namespace {

constexpr std::size_t kMaxManifestBytes = std::size_t{1} << 20;
constexpr std::size_t kMaxManifestLines = 100'000;

bool is_hex64(std::string_view s) {
  return s.size() == 64 && std::all_of(s.begin(), s.end(), [](char c) {
           return (c >= '0' && c <= '9') || (c >= 'a' && c <= 'f');
         });
}

// [A-Za-z0-9._+-][A-Za-z0-9._+/-]*, as the shell verifier accepts.
bool is_path_syntax(std::string_view p) {
  if (p.empty() || p.front() == '/') return false;
  return std::all_of(p.begin(), p.end(), [](char c) {
    return (c >= 'A' && c <= 'Z') || (c >= 'a' && c <= 'z') || (c >= '0' && c <= '9') || c == '.' ||
           c == '_' || c == '+' || c == '-' || c == '/';
  });
}

bool leaves_bundle(std::string_view p) {
  if (p.find("//") != std::string_view::npos || p.back() == '/') return true;
  std::size_t start = 0;
  while (start <= p.size()) {
    const std::size_t end = std::min(p.find('/', start), p.size());
    const std::string_view part = p.substr(start, end - start);
    if (part == "." || part == "..") return true;
    start = end + 1;
  }
  return false;
}

}  // namespace

std::vector<ManifestEntry> read_manifest(const fs::path& dir) {
  const fs::path file = dir / "MANIFEST.sha256";
  std::error_code ec;
  if (!fs::is_directory(dir, ec)) core::fail("verify-bundle: ", dir.string(), ": not a directory");
  if (!fs::is_regular_file(file, ec))
    core::fail("verify-bundle: ", dir.string(), ": MANIFEST.sha256 is missing");
  const std::string text = core::read_file(file, kMaxManifestBytes);
  std::vector<ManifestEntry> entries;
  std::set<std::string> seen;
  std::istringstream in(text);
  std::size_t line_no = 0;
  for (std::string line; std::getline(in, line);) {
    if (++line_no > kMaxManifestLines)
      core::fail("verify-bundle: ", dir.string(), ": MANIFEST.sha256 has more than ",
                 kMaxManifestLines, " lines");
    if (line.size() < 67 || !is_hex64(std::string_view(line).substr(0, 64)) ||
        line.compare(64, 2, "  ") != 0 || !is_path_syntax(std::string_view(line).substr(66)))
      core::fail("verify-bundle: ", dir.string(), ": MANIFEST.sha256 line ", line_no,
                 " is malformed: ", line);
    ManifestEntry e{line.substr(0, 64), line.substr(66)};
    if (leaves_bundle(e.path))
      core::fail("verify-bundle: ", dir.string(), ": MANIFEST.sha256 line ", line_no,
                 " names a path outside the bundle: ", line);
    if (!seen.insert(e.path).second)
      core::fail("verify-bundle: ", dir.string(), ": MANIFEST.sha256 lists ", e.path, " twice");
    entries.push_back(std::move(e));
  }
  for (const char* required : {"bin/floorcast", "data/building.yaml", "BUNDLE.txt"})
    if (!seen.count(required))
      core::fail("verify-bundle: ", dir.string(), ": MANIFEST.sha256 does not list ", required);
  return entries;
}

void verify_listed_file(const fs::path& dir, const std::vector<ManifestEntry>& manifest,
                        const std::string& relative_path) {
  const auto it = std::find_if(manifest.begin(), manifest.end(),
                               [&](const ManifestEntry& e) { return e.path == relative_path; });
  if (it == manifest.end())
    core::fail("verify-bundle: ", dir.string(), ": ", relative_path,
               " is not in MANIFEST.sha256 (unexpected file)");
  std::error_code ec;
  if (!fs::exists(dir / it->path, ec))
    core::fail("verify-bundle: ", dir.string(), ": ", it->path, " is missing");
  if (core::sha256_file(dir / it->path) != it->sha256)
    core::fail("verify-bundle: ", dir.string(), ": ", it->path,
               " does not match MANIFEST.sha256 (modified or corrupt)");
}

Report verify_bundle(const fs::path& dir, Depth depth) {
  const auto manifest = read_manifest(dir);
  std::set<std::string> listed;
  for (const auto& e : manifest) listed.insert(e.path);

  // Only regular files and directories (a link could point anywhere), nothing unlisted.
  std::error_code ec;
  for (auto it = fs::recursive_directory_iterator(dir, ec);
       it != fs::recursive_directory_iterator(); it.increment(ec)) {
    if (ec) core::fail("verify-bundle: ", dir.string(), ": cannot list: ", ec.message());
    const fs::path rel = it->path().lexically_relative(dir);  // never follows links
    const auto status = it->symlink_status();
    if (fs::is_directory(status)) continue;
    if (!fs::is_regular_file(status))
      core::fail("verify-bundle: ", dir.string(), ": ", rel.string(),
                 " is not a regular file (links and devices are refused)");
    if (rel == "MANIFEST.sha256") continue;
    if (!listed.count(rel.generic_string()))
      core::fail("verify-bundle: ", dir.string(), ": ", rel.string(),
                 " is not in MANIFEST.sha256 (unexpected file)");
  }
  Report r;
  for (const auto& e : manifest) {
    const fs::path p = dir / e.path;
    if (!fs::is_regular_file(fs::symlink_status(p, ec)))
      core::fail("verify-bundle: ", dir.string(), ": ", e.path, " is missing");
    r.bytes += fs::file_size(p, ec);
    ++r.files;
  }
  if (depth == Depth::Full) {
    for (const auto& e : manifest)
      if (core::sha256_file(dir / e.path) != e.sha256)
        core::fail("verify-bundle: ", dir.string(), ": ", e.path,
                   " does not match MANIFEST.sha256 (modified or corrupt)");
    // The manifest says the files are the ones bundled; these say they belong together.
    for (const auto& e : manifest)
      if (fs::path(e.path).filename() == "rays.h5") verify_table_against_grid(dir, e.path, depth);
  }
  return r;
}

void verify_table_against_grid(const fs::path& dir, const std::string& rays_relative, Depth depth) {
  const fs::path rays = dir / rays_relative;
  const fs::path grid_rel = fs::path(rays_relative).parent_path() / "grid.h5";
  std::error_code ec;
  if (!fs::is_regular_file(fs::symlink_status(dir / grid_rel, ec)))
    core::fail("verify-bundle: ", dir.string(), ": ", grid_rel.string(), ", the grid ",
               rays_relative, " was cast from, is not in the bundle");
  const std::string grid_sha = artifacts::read_grid_file(dir / grid_rel).grid_sha256;
  try {
    const artifacts::RayTable table = artifacts::RayTable::open(rays, {grid_sha, {}, {}});
    if (depth == Depth::Full) table.verify_all();
  } catch (const core::StaleArtifactError& e) {
    throw core::StaleArtifactError(core::str_cat("verify-bundle: ", dir.string(), ": ",
                                                 rays_relative, " does not belong to ",
                                                 grid_rel.string(), ": ", e.what()));
  } catch (const core::Error& e) {
    core::fail("verify-bundle: ", dir.string(), ": ", e.what());
  }
}

}  // namespace floorcast::bundle

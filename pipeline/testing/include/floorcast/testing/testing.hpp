#pragma once
// Test helpers: a scratch directory per test, and the shared real-world datasets.
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <optional>
#include <random>
#include <sstream>
#include <string>

namespace floorcast::testing {

// A fresh directory under the system temp dir, removed with everything in it at scope exit.
class TempDir {
 public:
  TempDir() {
    std::random_device rd;
    path_ = std::filesystem::temp_directory_path() /
            ("floorcast-test-" + std::to_string(rd()) + "-" + std::to_string(rd()));
    std::filesystem::create_directories(path_);
  }
  ~TempDir() {
    std::error_code ec;
    std::filesystem::remove_all(path_, ec);
  }
  TempDir(const TempDir&) = delete;
  TempDir& operator=(const TempDir&) = delete;
  const std::filesystem::path& path() const { return path_; }
  std::filesystem::path operator/(const std::string& name) const { return path_ / name; }

 private:
  std::filesystem::path path_;
};

inline void write_text(const std::filesystem::path& p, const std::string& text) {
  std::ofstream(p, std::ios::binary) << text;
}

// The whole file as bytes ("" when it cannot be read).
inline std::string read_text(const std::filesystem::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

// A command line run as a user runs it: exit code, stdout and stderr (kept in `dir`).
struct CommandResult {
  int code;  // the exit status; -1 when the process did not exit normally (a signal)
  std::string out, err;
};
inline CommandResult run_command(const std::string& exe, const std::string& args,
                                 const TempDir& dir) {
  const std::string out = (dir / "stdout").string(), err = (dir / "stderr").string();
  const int status = std::system((exe + " " + args + " >" + out + " 2>" + err).c_str());
  return {WIFEXITED(status) ? WEXITSTATUS(status) : -1, read_text(out), read_text(err)};
}

// ../shared/datasets (or $FLOORCAST_DATASETS) if present.
inline std::optional<std::filesystem::path> datasets_dir() {
  const char* env = std::getenv("FLOORCAST_DATASETS");
  std::filesystem::path p = env ? env : "../shared/datasets";
  if (std::filesystem::is_directory(p)) return p;
  return std::nullopt;
}

// Files in the directory other than `keep`, e.g. temporaries an aborted write left behind.
inline int count_files(const std::filesystem::path& dir) {
  int n = 0;
  for ([[maybe_unused]] const auto& e : std::filesystem::directory_iterator(dir)) ++n;
  return n;
}

}  // namespace floorcast::testing

// Skips the current test with a message unless datasets/<sub> exists; binds `var` to its path.
#define FLOORCAST_DATASET_OR_SKIP(var, sub)                                               \
  const auto var##_root = ::floorcast::testing::datasets_dir();                           \
  if (!var##_root || !std::filesystem::exists(*var##_root / (sub)))                       \
    GTEST_SKIP() << "dataset " << (sub) << " not found (set FLOORCAST_DATASETS or place " \
                 << "../shared/datasets beside the project)";                             \
  const std::filesystem::path var = *var##_root / (sub)

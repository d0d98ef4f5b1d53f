#pragma once
// Atomic writes (DESIGN.md "Writes are atomic"): every tool writes to a temporary file beside
// the target and renames it over the target only on success, so an interrupted run never leaves a
// half-written artifact that a later stage (or the robot) would map.
#include <filesystem>
#include <functional>
#include <string_view>
#include <vector>

namespace floorcast::core {

// Temporaries are named "<target>.tmp.<pid>.<random>" and registered while they live, so that
// - install_temporary_cleanup() makes SIGINT, SIGTERM and SIGHUP remove them (an interrupted
//   raycast-gen left 150-260 MB of rays.h5.tmp.* behind, issue 16), and
// - a new AtomicFile for the same target removes the temporaries of processes that are gone
//   (SIGKILL, a power cut): their PID no longer exists. (A PID reused since is taken for alive
//   and its temporary left; temporaries on a file system shared between machines are not
//   swept correctly, as PIDs are per machine.)
class AtomicFile {
 public:
  // Picks a unique temporary path in the target's directory (same file system, so rename is
  // atomic), after sweeping the target's stale temporaries. Throws if the directory does not
  // exist or is not writable.
  explicit AtomicFile(std::filesystem::path target);
  ~AtomicFile();  // removes the temporary file unless commit() succeeded
  AtomicFile(const AtomicFile&) = delete;
  AtomicFile& operator=(const AtomicFile&) = delete;

  const std::filesystem::path& temp_path() const { return temp_; }
  const std::filesystem::path& target() const { return target_; }
  // fsyncs the temporary file and renames it over the target.
  void commit();

 private:
  std::filesystem::path target_;
  std::filesystem::path temp_;
  bool committed_ = false;
  int slot_ = -1;  // in the registry of live temporaries
};

// Installs handlers for SIGINT, SIGTERM and SIGHUP that unlink every live temporary (only
// unlink: async-signal-safe), then restore the default action and re-raise the signal, so the
// process still ends as the signal says. For the tools (raycast-gen, map-tools); the robot
// runtime has its own stop handling and does not call it.
void install_temporary_cleanup();

// The temporaries of `target` left by processes that no longer exist, which AtomicFile's
// constructor removes (exposed for tests and docs).
std::vector<std::filesystem::path> stale_temporaries(const std::filesystem::path& target);

// Writes `bytes` to `target` atomically.
void write_file_atomically(const std::filesystem::path& target, std::string_view bytes);

// Calls write(temp_path) and then commits; on an exception the temporary file is removed and
// the target is left as it was.
void write_atomically(const std::filesystem::path& target,
                      const std::function<void(const std::filesystem::path&)>& write);

}  // namespace floorcast::core

#pragma once
// Atomic writes (DESIGN.md "Writes are atomic"): every tool writes to a temporary file beside
// the target and renames it over the target only on success, so an interrupted run never leaves a
// half-written artifact that a later stage (or the robot) would map.
#include <filesystem>
#include <functional>
#include <string_view>

namespace floorcast::core {

class AtomicFile {
 public:
  // Picks a unique temporary path "<target>.tmp.<random>" in the target's directory (same file
  // system, so rename is atomic). Throws if the directory does not exist or is not writable.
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
};

// Writes `bytes` to `target` atomically.
void write_file_atomically(const std::filesystem::path& target, std::string_view bytes);

// Calls write(temp_path) and then commits; on an exception the temporary file is removed and
// the target is left as it was.
void write_atomically(const std::filesystem::path& target,
                      const std::function<void(const std::filesystem::path&)>& write);

}  // namespace floorcast::core

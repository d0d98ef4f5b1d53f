#pragma once
// The CSV outputs of `floorcast run` (issue 12's contract): --estimate (`t,module,x,y,theta`,
// one row per cycle) and --events (`t,kind,detail`). Each is written under a temporary name
// beside its target as the run goes (rows reach the disk at least every second) and renamed
// over the target by commit() (DESIGN.md "Writes are atomic"). A row is formatted into the
// stream's buffer: nothing is allocated per row.
#include <cstdio>
#include <filesystem>
#include <memory>
#include <string_view>

#include "floorcast/core/atomic_file.hpp"
#include "floorcast/robot/mission.hpp"

namespace floorcast::robot {

class CsvFile {
 public:
  CsvFile(const std::filesystem::path& target, const char* header);
  ~CsvFile();
  CsvFile(const CsvFile&) = delete;
  CsvFile& operator=(const CsvFile&) = delete;
  std::FILE* file() { return file_; }
  void flush_every(double t_s);  // flushes when a second of robot time has passed
  void commit();

 private:
  core::AtomicFile atomic_;
  std::FILE* file_ = nullptr;
  double last_flush_s_ = -1e300;
};

class EstimateCsv final : public TrackSink {
 public:
  explicit EstimateCsv(const std::filesystem::path& path);
  void row(double t_s, int module, const core::Pose2& pose) override;
  void commit() { csv_.commit(); }

 private:
  CsvFile csv_;
};

class EventCsv final : public EventSink {
 public:
  explicit EventCsv(const std::filesystem::path& path);
  // The detail is quoted when it holds a comma or a quote (RFC 4180).
  void event(double t_s, std::string_view kind, std::string_view detail) override;
  void commit() { csv_.commit(); }

 private:
  CsvFile csv_;
};

}  // namespace floorcast::robot

#pragma once
// TelemetryCsv: the robot's TelemetrySink (telemetry.hpp) writing one CSV row per cycle, the
// format of docs/formats.md#telemetry-csv (issue 12's contract):
//   t,sensors_ms,lidar_ms,localization_ms,navigation_ms,total_ms,scan,updated,module
// t in robot seconds (4 decimals), the five CycleTimes stages in milliseconds (3 decimals),
// scan and updated 0/1, module the current module id.
//
// Atomic: rows go to "<target>.tmp.<random>" while the run goes; close() (or the destructor)
// flushes, fsyncs and renames it over the target. A crash (a signal that kills the process, a
// power cut) leaves the .tmp file with every row up to the last flush and no target: the
// target is never half-written.
//
// Buffered and allocation-free per cycle: rows are formatted with snprintf into a fixed buffer
// made at construction and written with one write(2) once 4 KiB are pending (about every 60
// cycles, ~6 s at 10 Hz), so cycle() costs a formatted print and, rarely, a page-cache write.
#include <cstddef>
#include <filesystem>
#include <memory>

#include "floorcast/core/atomic_file.hpp"
#include "floorcast/robot/telemetry.hpp"

namespace floorcast::robot {

inline constexpr const char* kTelemetryHeader =
    "t,sensors_ms,lidar_ms,localization_ms,navigation_ms,total_ms,scan,updated,module";

class TelemetryCsv final : public TelemetrySink {
 public:
  // Creates the temporary file and writes the header; throws floorcast::core::Error when the
  // directory does not exist or is not writable.
  explicit TelemetryCsv(std::filesystem::path target);
  // Commits unless close() did; a failure here is reported on standard error, not thrown.
  ~TelemetryCsv() override;
  TelemetryCsv(const TelemetryCsv&) = delete;
  TelemetryCsv& operator=(const TelemetryCsv&) = delete;

  // Throws floorcast::core::Error on a non-finite time or stage (a caller's bug: the CSV
  // reader would refuse the file) or a failed write, and after close().
  void cycle(double t_s, const CycleTimes& times, bool scan, bool updated, int module) override;
  // Flushes, fsyncs and renames the temporary file over the target. Idempotent.
  void close();

  std::size_t rows() const { return rows_; }
  const std::filesystem::path& temp_path() const { return file_.temp_path(); }
  const std::filesystem::path& target() const { return file_.target(); }

 private:
  void flush();

  core::AtomicFile file_;
  int fd_ = -1;
  std::unique_ptr<char[]> buffer_;
  std::size_t used_ = 0, rows_ = 0;
  bool closed_ = false;
};

}  // namespace floorcast::robot

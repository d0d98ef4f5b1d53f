#pragma once
// Robot logs in memory, and the two formats floorcast reads: CARMEN (the Intel Research Lab
// log and most public laser logs) and floorcast's own (docs/log-format.md), which the runtime
// records and `floorcast replay` reads back.
#include <cstdint>
#include <filesystem>
#include <iosfwd>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "floorcast/core/pose.hpp"
#include "floorcast/core/time.hpp"

namespace floorcast::logs {

// Every record's stamp is the log's own time stamp (seconds since the log's epoch, to the
// nanosecond) on the robot's time line (floorcast/core/time.hpp).
struct OdometryRecord {
  core::TimePoint stamp;
  core::Pose2 pose;  // odometry frame, metres and radians
  double v_mps = 0.0;
  double w_radps = 0.0;
};

struct ScanRecord {
  core::TimePoint stamp;
  // Bearing of reading i: angle_min_rad + i * angle_increment_rad, LIDAR frame, counter-clockwise.
  double angle_min_rad = 0.0;
  double angle_increment_rad = 0.0;
  std::vector<float> ranges;             // metres; 0 = no return
  std::optional<core::Pose2> reference;  // pose in the map frame (CARMEN: corrected pose)
  std::optional<core::Pose2>
      odometry;  // odometry pose at the scan (CARMEN: odom_x, odom_y, odom_theta)
};

struct HazardRecord {
  core::TimePoint stamp;
  bool bump_left = false, bump_right = false;
  bool wheel_drop_left = false, wheel_drop_right = false;
  bool cliff_left = false, cliff_front_left = false, cliff_front_right = false, cliff_right = false;
  friend bool operator==(const HazardRecord&, const HazardRecord&) = default;
};

struct EstimateRecord {
  core::TimePoint stamp;
  core::Pose2 pose;                                        // map frame
  double var_x = 0, cov_xy = 0, var_y = 0, var_theta = 0;  // m^2, m^2, m^2, rad^2
  double lost = 0.0;                                       // the filter's health, 0..1
};

// What the run loop told the base (floorcast run --record).
struct CommandRecord {
  core::TimePoint stamp;
  double v_mps = 0.0;
  double w_radps = 0.0;
  friend bool operator==(const CommandRecord&, const CommandRecord&) = default;
};

// From this time on, map-frame records (EST) are in this module's frame (floorcast run
// --record; a single-module log needs none).
struct ModuleRecord {
  core::TimePoint stamp;
  int module = -1;
  friend bool operator==(const ModuleRecord&, const ModuleRecord&) = default;
};

struct Log {
  std::string format;  // "carmen" or "floorcast"
  std::vector<OdometryRecord> odometry;
  std::vector<ScanRecord> scans;
  std::vector<HazardRecord> hazards;
  std::vector<EstimateRecord> estimates;
  std::vector<CommandRecord> commands;
  std::vector<ModuleRecord> modules;
  std::size_t skipped_lines = 0;  // comments, PARAM, NEFF, SYNC and other message types
};

// CARMEN: ODOM, FLASER (any beam count), ROBOTLASER1; '#' comments, PARAM, NEFF and any other
// message type are skipped (counted). FLASER has no field of view: 180 degrees is assumed,
// spread as CARMEN's logger wrote them: an even count n from -90 degrees in steps of 180/n
// (180 beams: -90..+89), an odd count including both ends (181: -90..+90, 361: 0.5 degrees).
// Timestamps are the ipc_timestamp field; one printed in exponent form (1.13486e+09, 10 s
// resolution) is replaced by the logger timestamp when that one is finer. Ranges at or beyond
// `no_return_m` (CARMEN's max range marker, 81.83 m in the Intel log) become 0.
Log read_carmen(std::istream& in, std::string_view name, double no_return_m = 81.0);

// floorcast's own format (docs/log-format.md).
Log read_floorcast_log(std::istream& in, std::string_view name);

// Writes floorcast's format record by record, as a run produces them, so that recording needs
// no log in memory: the header on construction, then one line per call. Callers write records
// in time order (the format's rule; the reader does not sort). Nothing is buffered beyond the
// stream's own buffer.
class LogWriter {
 public:
  explicit LogWriter(std::ostream& out);
  void write(const OdometryRecord& o);
  void write(const ScanRecord& s);  // SCAN, and REF when the scan has a reference pose
  void write(const HazardRecord& h);
  void write(const EstimateRecord& e);
  void write(const CommandRecord& c);
  void write(const ModuleRecord& m);
  // Throws when the stream has failed (disk full, closed pipe), naming `name`.
  void check(std::string_view name) const;

 private:
  std::ostream& out_;
};

// A LogWriter into a file that appears only when the run is committed: the records go to a
// temporary file beside `path` (DESIGN.md "Writes are atomic"); commit() flushes, fsyncs and
// renames it over `path`. Without commit() (an exception, a crash) `path` is left as it was.
class LogFileWriter {
 public:
  explicit LogFileWriter(const std::filesystem::path& path);
  ~LogFileWriter();
  LogFileWriter(const LogFileWriter&) = delete;
  LogFileWriter& operator=(const LogFileWriter&) = delete;
  LogWriter& records() { return *writer_; }
  void commit();

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
  LogWriter* writer_ = nullptr;
};

// A whole log in memory, its records merged into time order (stable: at equal stamps odometry,
// then scans, hazards, estimates, commands, modules).
void write_floorcast_log(std::ostream& out, const Log& log);
void write_floorcast_log_file(const std::filesystem::path& path, const Log& log);  // atomically

// Reads either format from a file, gzip-compressed or not (by its magic bytes); the format is
// floorcast's when the first line is its header, CARMEN otherwise.
Log read_log_file(const std::filesystem::path& path, double carmen_no_return_m = 81.0);

// The odometry pose at time t, linearly interpolated (heading along the shorter arc) between
// the records around t; clamped to the first/last record. Throws when there is none.
core::Pose2 odometry_at(const std::vector<OdometryRecord>& odometry, core::TimePoint t);

}  // namespace floorcast::logs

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

// How a record kind's stamps run in file order. Real logs are not clean: the Intel log's scans
// step back 4 times (up to 0.86 s) and its ODOM stamps about 1500 times (some to 0); the CSAIL
// log prints every stamp as 1.13486e+09, so all its scans repeat one second. The readers count
// and locate these (the first kMaxTimeOrderLines of each) so a command can say so once
// (time_order_note); floorcast's own format refuses a stamp that goes backwards.
struct TimeOrder {
  static constexpr std::size_t kMaxTimeOrderLines = 5;
  std::size_t records = 0;
  std::size_t backwards = 0;  // earlier than the previous record of this kind
  std::size_t repeated = 0;   // equal to the previous record's stamp
  std::vector<std::size_t> backwards_lines, repeated_lines;  // line numbers, the first few
  core::Duration largest_step_back{};
  // Counts `stamp` read at `line`.
  void add(core::TimePoint stamp, std::size_t line);
  bool clean() const { return backwards == 0 && repeated == 0; }
  core::TimePoint last() const { return last_; }  // the latest record's stamp and line
  std::size_t last_line() const { return last_line_; }

 private:
  core::TimePoint last_{};
  std::size_t last_line_ = 0;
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
  TimeOrder scan_time;            // SCAN / FLASER / RLASER / ROBOTLASER1 stamps in file order
  TimeOrder odometry_time;        // ODOM stamps in file order
};

// One sentence for the user when the scans' (or, in floorcast's format, the odometry's) stamps
// repeat or step back, naming the file, the counts and the first lines; "" when they run
// forward. CARMEN ODOM stamps are not reported: no command uses them (CARMEN replays take the
// odometry pose of each scan line).
std::string time_order_note(const Log& log, std::string_view name);

// Limits of the readers (docs/log-format.md "Limits"): a line longer than kMaxLineBytes and a
// log whose text (inflated, for a .gz) exceeds LogReadOptions::max_text_bytes are refused with a
// message naming the file and the cap, before they are held in memory.
inline constexpr std::size_t kMaxLineBytes = std::size_t{8} << 20;              // 8 MiB
inline constexpr std::uint64_t kDefaultMaxLogBytes = std::uint64_t{512} << 20;  // 512 MiB

// CARMEN: ODOM, FLASER (any beam count), ROBOTLASER1; '#' comments, PARAM, NEFF and any other
// message type are skipped (counted). FLASER has no field of view: 180 degrees is assumed,
// spread as CARMEN's logger wrote them: an even count n from -90 degrees in steps of 180/n
// (180 beams: -90..+89), an odd count including both ends (181: -90..+90, 361: 0.5 degrees).
// Timestamps are the ipc_timestamp field; one printed in exponent form (1.13486e+09, 10 s
// resolution) is replaced by the logger timestamp when that one is finer. Ranges at or beyond
// `no_return_m` (CARMEN's max range marker, 81.83 m in the Intel log) become 0. Every record
// read must have exactly the fields its counts imply (a count that disagrees with the values
// present is refused, naming file, line and field); stamps out of order are counted
// (Log::scan_time, odometry_time), not refused: real CARMEN logs have them. A UTF-8 byte-order
// mark before the first line is skipped.
Log read_carmen(std::istream& in, std::string_view name, double no_return_m = 81.0);

// floorcast's own format (docs/log-format.md): exact field counts per record; a stamp earlier
// than the previous record of the same kind is refused (the format is written in time order),
// a repeated one counted.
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

struct LogReadOptions {
  double carmen_no_return_m = 81.0;
  // The most text a log may hold (after inflating a .gz): a 14 MB gzip file can inflate to
  // gigabytes, and the records read from it are held in memory. 512 MiB is about 5 hours of a
  // 360-beam LIDAR at 10 Hz recorded by `floorcast run --record`; the shared logs are 1-2 MB.
  std::uint64_t max_text_bytes = kDefaultMaxLogBytes;
};

// Reads either format from a file, gzip-compressed or not (by its magic bytes), streaming line
// by line from the file or the inflater (nothing but the records is held); the format is
// floorcast's when the first line is its header, CARMEN otherwise.
Log read_log_file(const std::filesystem::path& path, const LogReadOptions& options);
Log read_log_file(const std::filesystem::path& path, double carmen_no_return_m = 81.0);

// A log file's text as read_log_file reads it: inflated when gzip-compressed (by its magic
// bytes), refused past `max_text_bytes` with read_log_file's message. For tools that rewrite a
// log line by line and must keep what they do not change byte for byte (floorcast noisy-log).
std::string read_log_text(const std::filesystem::path& path,
                          std::uint64_t max_text_bytes = kDefaultMaxLogBytes);

// The odometry pose at time t, linearly interpolated (heading along the shorter arc) between
// the records around t; clamped to the first/last record. Throws when there is none.
core::Pose2 odometry_at(const std::vector<OdometryRecord>& odometry, core::TimePoint t);

}  // namespace floorcast::logs

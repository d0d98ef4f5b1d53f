#include "floorcast/logs/log.hpp"

#include <zlib.h>

#include <algorithm>
#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstring>
#include <fstream>
#include <istream>
#include <numbers>
#include <ostream>
#include <sstream>
#include <streambuf>

#include "floorcast/core/atomic_file.hpp"
#include "floorcast/core/error.hpp"
#include "floorcast/core/file_io.hpp"
#include "floorcast/core/limits.hpp"

namespace floorcast::logs {
namespace {

constexpr std::size_t kMaxReadings = 100000;  // per scan: guards allocations from a bad count

// Splits a line into whitespace-separated fields (views into `line`).
void split(std::string_view line, std::vector<std::string_view>& out) {
  out.clear();
  std::size_t i = 0;
  while (i < line.size()) {
    while (i < line.size() && (line[i] == ' ' || line[i] == '\t' || line[i] == '\r')) ++i;
    const std::size_t j = i;
    while (i < line.size() && line[i] != ' ' && line[i] != '\t' && line[i] != '\r') ++i;
    if (i > j) out.push_back(line.substr(j, i - j));
  }
}

constexpr std::string_view kBom = "\xEF\xBB\xBF";

// Lines of a stream, each at most kMaxLineBytes (checked before it is held: a file without a
// newline must not become one multi-gigabyte string), a UTF-8 byte-order mark before the first
// dropped. One line can be pushed back (format detection reads ahead).
class LineReader {
 public:
  LineReader(std::istream& in, std::string_view name)
      : in_(in), name_(name), buf_(new char[kMaxLineBytes + 1]) {}
  bool next(std::string_view& line) {
    if (pushed_back_) {
      pushed_back_ = false;
      line = line_;
      return true;
    }
    if (!in_.good()) return false;
    in_.getline(buf_.get(), std::streamsize(kMaxLineBytes + 1));
    const auto n = std::size_t(in_.gcount());
    if (in_.fail() && !in_.eof())
      core::fail(name_, ":", line_no_ + 1, ": line longer than ", kMaxLineBytes >> 20,
                 " MiB (a log line holds one record; is this a log?)");
    if (n == 0 && in_.eof()) return false;
    ++line_no_;
    // getline drops the newline it extracted and counts it; at the end of input there is none.
    line_ = std::string_view(buf_.get(), in_.eof() ? n : n - 1);
    if (line_no_ == 1 && line_.starts_with(kBom)) line_.remove_prefix(kBom.size());
    line = line_;
    return true;
  }
  void push_back() { pushed_back_ = true; }
  std::size_t line_no() const { return line_no_; }
  std::string_view name() const { return name_; }

 private:
  std::istream& in_;
  std::string_view name_;
  std::unique_ptr<char[]> buf_;
  std::string_view line_;
  std::size_t line_no_ = 0;
  bool pushed_back_ = false;
};

struct LineParser {
  std::string_view name;
  std::size_t line_no = 0;
  const std::vector<std::string_view>* f = nullptr;

  [[noreturn]] void error(const std::string& what) const {
    core::fail(name, ":", line_no, ": ", what);
  }
  void need(std::size_t n) const {
    if (f->size() < n)
      error(core::str_cat((*f)[0], ": ", f->size(), " fields, expected at least ", n));
  }
  // A record whose length is fixed by its counts: extra values would otherwise be read as the
  // fields after them (a FLASER count of 100 with 180 ranges made 80 ranges the pose and time).
  void exactly(std::size_t n, std::string_view layout) const {
    if (f->size() != n)
      error(core::str_cat((*f)[0], ": ", f->size(), " fields, expected ", n, " (", layout, ")"));
  }
  double num(std::size_t i, const char* field) const {
    if (i >= f->size()) error(core::str_cat((*f)[0], ": missing field ", field));
    const std::string_view s = (*f)[i];
    double v = 0;
    const auto [end, ec] = std::from_chars(s.data(), s.data() + s.size(), v);
    if (ec != std::errc() || end != s.data() + s.size() || !std::isfinite(v))
      error(core::str_cat((*f)[0], ": field ", field, " = '", s, "' is not a finite number"));
    return v;
  }
  // A time stamp: a finite number a core::TimePoint can hold (limits::kTimeStamp).
  core::TimePoint stamp(std::size_t i, const char* field) const {
    const double v = num(i, field);
    if (!core::limits::kTimeStamp.contains(v))
      core::limits::kTimeStamp.check(
          v, core::str_cat(name, ":", line_no, ": ", (*f)[0], ": field ", field));
    return core::time_at(v);
  }
  std::size_t count(std::size_t i, const char* field) const {
    const double v = num(i, field);
    if (v < 0 || v != std::floor(v) || v > double(kMaxReadings))
      error(core::str_cat((*f)[0], ": ", field, " = ", v, " is not a count in 0..", kMaxReadings));
    return std::size_t(v);
  }
  bool flag(std::size_t i, const char* field) const {
    const double v = num(i, field);
    if (v != 0 && v != 1) error(core::str_cat((*f)[0], ": ", field, " = ", v, ": expected 0 or 1"));
    return v == 1;
  }
};

bool coarse(std::string_view s) { return s.find_first_of("eE") != std::string_view::npos; }

core::TimePoint carmen_time(const LineParser& p, std::size_t ipc, std::size_t logger) {
  const core::TimePoint t = p.stamp(ipc, "ipc_timestamp");
  if (logger < p.f->size() && coarse((*p.f)[ipc]) && !coarse((*p.f)[logger]))
    return p.stamp(logger, "logger_timestamp");
  return t;
}

std::vector<float> read_ranges(const LineParser& p, std::size_t first, std::size_t n,
                               double no_return_m) {
  std::vector<float> r(n);
  for (std::size_t i = 0; i < n; ++i) {
    const double v = p.num(first + i, "range");
    if (v < 0) p.error(core::str_cat("range ", i, " = ", v, " is negative"));
    r[i] = v >= no_return_m ? 0.0f : float(v);
  }
  return r;
}

// floorcast's format is written in time order (LogWriter's contract): per record kind, a stamp
// earlier than the previous one is refused with both lines. Equal stamps are allowed (counted).
void in_order(const LineParser& p, TimeOrder& order, core::TimePoint t, std::string_view kind) {
  if (order.records > 0 && t < order.last())
    p.error(core::str_cat(kind, ": t = ", core::to_seconds(t), " s is earlier than the previous ",
                          kind, "'s t = ", core::to_seconds(order.last()), " s at line ",
                          order.last_line(), " (records are in time order, docs/log-format.md)"));
  order.add(t, p.line_no);
}

Log carmen_lines(LineReader& lines, double no_return_m) {
  Log log;
  log.format = "carmen";
  std::string_view line;
  std::vector<std::string_view> f;
  LineParser p{lines.name(), 0, &f};
  while (lines.next(line)) {
    p.line_no = lines.line_no();
    split(line, f);
    if (f.empty()) continue;
    const std::string_view type = f[0];
    if (type[0] == '#') {
      ++log.skipped_lines;
    } else if (type == "ODOM") {
      p.exactly(10, "ODOM x y theta tv rv accel ipc_timestamp host logger_timestamp");
      OdometryRecord o;
      o.pose = {p.num(1, "x"), p.num(2, "y"), core::wrap_angle(p.num(3, "theta"))};
      o.v_mps = p.num(4, "tv");
      o.w_radps = p.num(5, "rv");
      o.stamp = carmen_time(p, 7, 9);
      log.odometry_time.add(o.stamp, p.line_no);
      log.odometry.push_back(o);
    } else if (type == "FLASER" || type == "RLASER") {
      // FLASER n r1..rn x y theta odom_x odom_y odom_theta ipc_timestamp host logger_timestamp
      p.need(2);
      const std::size_t n = p.count(1, "num_readings");
      p.exactly(2 + n + 9,
                core::str_cat("num_readings = ", n, ": ", type, " n, ", n,
                              " ranges, x y theta odom_x odom_y odom_theta ipc_timestamp host "
                              "logger_timestamp"));
      ScanRecord s;
      s.ranges = read_ranges(p, 2, n, no_return_m);
      const std::size_t b = 2 + n;
      s.reference =
          core::Pose2{p.num(b, "x"), p.num(b + 1, "y"), core::wrap_angle(p.num(b + 2, "theta"))};
      s.odometry = core::Pose2{p.num(b + 3, "odom_x"), p.num(b + 4, "odom_y"),
                               core::wrap_angle(p.num(b + 5, "odom_theta"))};
      s.stamp = carmen_time(p, b + 6, b + 8);
      const double fov = std::numbers::pi;
      s.angle_min_rad = -fov / 2;
      s.angle_increment_rad = n % 2 == 0 ? fov / double(std::max<std::size_t>(n, 1))
                                         : fov / double(std::max<std::size_t>(n - 1, 1));
      if (type == "RLASER") s.angle_min_rad += std::numbers::pi;  // the rear laser looks backwards
      log.scan_time.add(s.stamp, p.line_no);
      log.scans.push_back(std::move(s));
    } else if (type == "ROBOTLASER1") {
      // ROBOTLASER1 laser_type start_angle fov angular_res max_range accuracy remission_mode
      //   n r1..rn n_remissions rem1..remk laser_x laser_y laser_theta robot_x robot_y
      //   robot_theta tv rv forward_safety side_safety turn_axis ipc_timestamp host
      //   logger_timestamp
      p.need(9);
      ScanRecord s;
      s.angle_min_rad = p.num(2, "start_angle");
      s.angle_increment_rad = p.num(4, "angular_resolution");
      const double max_range = p.num(5, "maximum_range");
      const std::size_t n = p.count(8, "num_readings");
      p.need(9 + n + 1);
      const std::size_t nrem = p.count(9 + n, "num_remissions");
      const std::size_t b = 9 + n + 1 + nrem;
      p.exactly(b + 14, core::str_cat("num_readings = ", n, ", num_remissions = ", nrem,
                                      ": 8 laser fields, n ranges, m remissions, 11 pose and "
                                      "motion fields, ipc_timestamp host logger_timestamp"));
      s.ranges =
          read_ranges(p, 9, n, std::min(no_return_m, max_range > 0 ? max_range : no_return_m));
      // The robot pose is the reference (and the odometry, as CARMEN logs only one pose here).
      const core::Pose2 robot{p.num(b + 3, "robot_x"), p.num(b + 4, "robot_y"),
                              core::wrap_angle(p.num(b + 5, "robot_theta"))};
      s.reference = robot;
      s.odometry = robot;
      s.stamp = carmen_time(p, b + 11, b + 13);
      log.scan_time.add(s.stamp, p.line_no);
      log.scans.push_back(std::move(s));
    } else {
      ++log.skipped_lines;  // PARAM, NEFF, SYNC, TRUEPOS, RAWLASER* and anything else
    }
  }
  return log;
}

Log floorcast_lines(LineReader& lines) {
  Log log;
  log.format = "floorcast";
  std::string_view line;
  std::vector<std::string_view> f;
  LineParser p{lines.name(), 0, &f};
  TimeOrder hazard_time, estimate_time, command_time, module_time;
  bool header = false;
  while (lines.next(line)) {
    p.line_no = lines.line_no();
    split(line, f);
    if (f.empty() || f[0][0] == '#') continue;
    if (!header) {
      if (f.size() != 2 || f[0] != "floorcast-log")
        p.error("expected the header 'floorcast-log 1'");
      if (f[1] != "1")
        p.error(core::str_cat("format version ", f[1], " is not supported (expected 1)"));
      header = true;
      continue;
    }
    const std::string_view type = f[0];
    if (type == "ODOM") {
      p.exactly(7, "ODOM t x y theta v w");
      const core::TimePoint t = p.stamp(1, "t");
      in_order(p, log.odometry_time, t, type);
      log.odometry.push_back({t,
                              {p.num(2, "x"), p.num(3, "y"), core::wrap_angle(p.num(4, "theta"))},
                              p.num(5, "v"),
                              p.num(6, "w")});
    } else if (type == "SCAN") {
      p.need(5);
      ScanRecord s;
      s.stamp = p.stamp(1, "t");
      s.angle_min_rad = p.num(2, "angle_min");
      s.angle_increment_rad = p.num(3, "angle_increment");
      const std::size_t n = p.count(4, "n");
      if (f.size() != 5 + n)
        p.error(core::str_cat("SCAN: ", f.size() - 5, " ranges, field n says ", n));
      s.ranges = read_ranges(p, 5, n, std::numeric_limits<double>::infinity());
      in_order(p, log.scan_time, s.stamp, type);
      log.scans.push_back(std::move(s));
    } else if (type == "REF") {
      p.exactly(5, "REF t x y theta");
      const core::TimePoint t = p.stamp(1, "t");
      if (log.scans.empty() || log.scans.back().stamp != t)
        p.error("REF must follow the SCAN with the same timestamp");
      log.scans.back().reference =
          core::Pose2{p.num(2, "x"), p.num(3, "y"), core::wrap_angle(p.num(4, "theta"))};
    } else if (type == "HAZARD") {
      p.exactly(10, "HAZARD t and 8 flags");
      HazardRecord h;
      h.stamp = p.stamp(1, "t");
      h.bump_left = p.flag(2, "bump_left");
      h.bump_right = p.flag(3, "bump_right");
      h.wheel_drop_left = p.flag(4, "wheel_drop_left");
      h.wheel_drop_right = p.flag(5, "wheel_drop_right");
      h.cliff_left = p.flag(6, "cliff_left");
      h.cliff_front_left = p.flag(7, "cliff_front_left");
      h.cliff_front_right = p.flag(8, "cliff_front_right");
      h.cliff_right = p.flag(9, "cliff_right");
      in_order(p, hazard_time, h.stamp, type);
      log.hazards.push_back(h);
    } else if (type == "EST") {
      p.exactly(10, "EST t x y theta var_x cov_xy var_y var_theta lost");
      EstimateRecord e;
      e.stamp = p.stamp(1, "t");
      e.pose = {p.num(2, "x"), p.num(3, "y"), core::wrap_angle(p.num(4, "theta"))};
      e.var_x = p.num(5, "var_x");
      e.cov_xy = p.num(6, "cov_xy");
      e.var_y = p.num(7, "var_y");
      e.var_theta = p.num(8, "var_theta");
      e.lost = p.num(9, "lost");
      in_order(p, estimate_time, e.stamp, type);
      log.estimates.push_back(e);
    } else if (type == "CMD") {
      p.exactly(4, "CMD t v w");
      const core::TimePoint t = p.stamp(1, "t");
      in_order(p, command_time, t, type);
      log.commands.push_back({t, p.num(2, "v"), p.num(3, "w")});
    } else if (type == "MODULE") {
      p.exactly(3, "MODULE t module");
      const core::TimePoint t = p.stamp(1, "t");
      in_order(p, module_time, t, type);
      log.modules.push_back({t, int(p.count(2, "module"))});
    } else {
      p.error(core::str_cat("unknown record type '", type,
                            "' (expected ODOM, SCAN, REF, HAZARD, EST, CMD, MODULE)"));
    }
  }
  if (!header) core::fail(lines.name(), ": empty log (no 'floorcast-log 1' header)");
  return log;
}

std::string lines_list(const std::vector<std::size_t>& lines, std::size_t total) {
  std::string s;
  for (const std::size_t l : lines) s += core::str_cat(s.empty() ? "" : ", ", l);
  if (total > lines.size()) s += ", ...";
  return s;
}

std::string order_note(const TimeOrder& o, std::string_view what) {
  std::string s;
  if (o.repeated > 0)
    s = core::str_cat(o.repeated, " of ", o.records, " ", what, " repeat the previous stamp (line ",
                      lines_list(o.repeated_lines, o.repeated), ")");
  if (o.backwards > 0)
    s += core::str_cat(s.empty() ? "" : ", ", o.backwards, " of ", o.records, " ", what,
                       " step back in time (by up to ", core::to_seconds(o.largest_step_back),
                       " s; line ", lines_list(o.backwards_lines, o.backwards), ")");
  return s;
}

}  // namespace

void TimeOrder::add(core::TimePoint stamp, std::size_t line) {
  if (records > 0) {
    if (stamp < last_) {
      ++backwards;
      if (backwards_lines.size() < kMaxTimeOrderLines) backwards_lines.push_back(line);
      largest_step_back = std::max(largest_step_back, last_ - stamp);
    } else if (stamp == last_) {
      ++repeated;
      if (repeated_lines.size() < kMaxTimeOrderLines) repeated_lines.push_back(line);
    }
  }
  last_ = stamp;
  last_line_ = line;
  ++records;
}

std::string time_order_note(const Log& log, std::string_view name) {
  std::string s = order_note(log.scan_time, "scans");
  if (log.format == "floorcast") {
    const std::string o = order_note(log.odometry_time, "ODOM records");
    if (!o.empty()) s += (s.empty() ? "" : "; ") + o;
  }
  if (s.empty()) return s;
  return core::str_cat(name, ": ", s,
                       "; the scans are taken in file order (docs/log-format.md \"Time order\")");
}

Log read_carmen(std::istream& in, std::string_view name, double no_return_m) {
  LineReader lines(in, name);
  return carmen_lines(lines, no_return_m);
}

Log read_floorcast_log(std::istream& in, std::string_view name) {
  LineReader lines(in, name);
  return floorcast_lines(lines);
}

LogWriter::LogWriter(std::ostream& out) : out_(out) { out_ << "floorcast-log 1\n"; }

void LogWriter::write(const OdometryRecord& o) {
  char buf[256];
  std::snprintf(buf, sizeof buf, "ODOM %.6f %.6f %.6f %.6f %.4f %.4f\n", core::to_seconds(o.stamp),
                o.pose.x, o.pose.y, o.pose.theta, o.v_mps, o.w_radps);
  out_ << buf;
}

void LogWriter::write(const ScanRecord& s) {
  char buf[256];
  std::snprintf(buf, sizeof buf, "SCAN %.6f %.9f %.9f %zu", core::to_seconds(s.stamp),
                s.angle_min_rad, s.angle_increment_rad, s.ranges.size());
  out_ << buf;
  for (float r : s.ranges) {
    std::snprintf(buf, sizeof buf, " %.4f", double(r));
    out_ << buf;
  }
  out_ << "\n";
  if (s.reference) {
    std::snprintf(buf, sizeof buf, "REF %.6f %.6f %.6f %.6f\n", core::to_seconds(s.stamp),
                  s.reference->x, s.reference->y, s.reference->theta);
    out_ << buf;
  }
}

void LogWriter::write(const HazardRecord& h) {
  char buf[256];
  std::snprintf(buf, sizeof buf, "HAZARD %.6f %d %d %d %d %d %d %d %d\n", core::to_seconds(h.stamp),
                h.bump_left, h.bump_right, h.wheel_drop_left, h.wheel_drop_right, h.cliff_left,
                h.cliff_front_left, h.cliff_front_right, h.cliff_right);
  out_ << buf;
}

void LogWriter::write(const EstimateRecord& e) {
  char buf[256];
  std::snprintf(buf, sizeof buf, "EST %.6f %.6f %.6f %.6f %.9g %.9g %.9g %.9g %.6f\n",
                core::to_seconds(e.stamp), e.pose.x, e.pose.y, e.pose.theta, e.var_x, e.cov_xy,
                e.var_y, e.var_theta, e.lost);
  out_ << buf;
}

void LogWriter::write(const CommandRecord& c) {
  char buf[128];
  std::snprintf(buf, sizeof buf, "CMD %.6f %.4f %.4f\n", core::to_seconds(c.stamp), c.v_mps,
                c.w_radps);
  out_ << buf;
}

void LogWriter::write(const ModuleRecord& m) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "MODULE %.6f %d\n", core::to_seconds(m.stamp), m.module);
  out_ << buf;
}

void LogWriter::check(std::string_view name) const {
  if (!out_) core::fail(name, ": writing the log failed");
}

struct LogFileWriter::Impl {
  core::AtomicFile file;
  std::ofstream out;
  LogWriter writer;
  explicit Impl(const std::filesystem::path& path)
      : file(path), out(open(file.temp_path())), writer(out) {}
  static std::ofstream open(const std::filesystem::path& p) {
    std::ofstream f(p, std::ios::binary | std::ios::trunc);
    if (!f) core::fail(p.string(), ": cannot open for writing");
    return f;
  }
};

LogFileWriter::LogFileWriter(const std::filesystem::path& path)
    : impl_(std::make_unique<Impl>(path)), writer_(&impl_->writer) {}

LogFileWriter::~LogFileWriter() = default;

void LogFileWriter::commit() {
  impl_->out.flush();
  impl_->writer.check(impl_->file.target().string());
  impl_->out.close();
  if (!impl_->out) core::fail(impl_->file.target().string(), ": closing the log failed");
  impl_->file.commit();
}

void write_floorcast_log(std::ostream& out, const Log& log) {
  // Records are written in time order, as the runtime records them.
  struct Item {
    core::TimePoint t;
    int kind;
    std::size_t i;
  };
  std::vector<Item> items;
  items.reserve(log.odometry.size() + log.scans.size() + log.hazards.size() + log.estimates.size() +
                log.commands.size() + log.modules.size());
  for (std::size_t i = 0; i < log.odometry.size(); ++i)
    items.push_back({log.odometry[i].stamp, 0, i});
  for (std::size_t i = 0; i < log.scans.size(); ++i) items.push_back({log.scans[i].stamp, 1, i});
  for (std::size_t i = 0; i < log.hazards.size(); ++i)
    items.push_back({log.hazards[i].stamp, 2, i});
  for (std::size_t i = 0; i < log.estimates.size(); ++i)
    items.push_back({log.estimates[i].stamp, 3, i});
  for (std::size_t i = 0; i < log.commands.size(); ++i)
    items.push_back({log.commands[i].stamp, 4, i});
  for (std::size_t i = 0; i < log.modules.size(); ++i)
    items.push_back({log.modules[i].stamp, 5, i});
  std::stable_sort(items.begin(), items.end(),
                   [](const Item& a, const Item& b) { return a.t < b.t; });
  LogWriter w(out);
  for (const Item& it : items) {
    switch (it.kind) {
      case 0:
        w.write(log.odometry[it.i]);
        break;
      case 1:
        w.write(log.scans[it.i]);
        break;
      case 2:
        w.write(log.hazards[it.i]);
        break;
      case 3:
        w.write(log.estimates[it.i]);
        break;
      case 4:
        w.write(log.commands[it.i]);
        break;
      default:
        w.write(log.modules[it.i]);
    }
  }
}

void write_floorcast_log_file(const std::filesystem::path& path, const Log& log) {
  std::ostringstream out;
  write_floorcast_log(out, log);
  core::write_file_atomically(path, out.str());
}

namespace {

// A log file's text as a stream: zlib's gzread inflates a gzip file and passes any other file
// through unchanged (gzdirect), so plain logs, .gz logs and pipes read the same way, in 64 KiB
// pieces. The text is counted as it comes: past `cap` bytes the stream ends and error() says
// why, before the records read from it can exhaust memory.
class LogTextBuf final : public std::streambuf {
 public:
  LogTextBuf(const std::filesystem::path& path, std::uint64_t cap) : path_(path), cap_(cap) {
    gz_ = gzopen(path.c_str(), "rb");
    if (!gz_) core::fail(path.string(), ": cannot open: ", std::strerror(errno));
  }
  ~LogTextBuf() override { gzclose(gz_); }
  LogTextBuf(const LogTextBuf&) = delete;
  LogTextBuf& operator=(const LogTextBuf&) = delete;
  const std::string& error() const { return error_; }

 protected:
  int_type underflow() override {
    if (gptr() < egptr()) return traits_type::to_int_type(*gptr());
    if (!error_.empty()) return traits_type::eof();
    const int n = gzread(gz_, buf_, sizeof buf_);
    int err = Z_OK;
    const char* msg = gzerror(gz_, &err);
    if (n < 0 || (err != Z_OK && err != Z_STREAM_END)) {
      error_ = core::str_cat(path_.string(), ": ", gzdirect(gz_) ? "read: " : "gzip: ", msg,
                             " after ", text_, " bytes");
      return traits_type::eof();
    }
    if (n == 0) return traits_type::eof();
    text_ += std::uint64_t(n);
    if (text_ > cap_) {
      error_ = core::str_cat(path_.string(), ": ", gzdirect(gz_) ? "holds" : "inflates to",
                             " more than ", cap_ >> 20,
                             " MiB of text, the cap on a log's size (raise it with "
                             "--max-log-mib if the log is genuine; docs/log-format.md \"Limits\")");
      return traits_type::eof();
    }
    setg(buf_, buf_, buf_ + n);
    return traits_type::to_int_type(*gptr());
  }

 private:
  gzFile gz_ = nullptr;
  std::filesystem::path path_;
  std::uint64_t cap_;
  std::uint64_t text_ = 0;
  std::string error_;
  char buf_[1 << 16];
};

}  // namespace

Log read_log_file(const std::filesystem::path& path, const LogReadOptions& options) {
  if (options.max_text_bytes < 1)
    core::fail(path.string(), ": the cap on a log's size must be at least 1 byte");
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec))
    core::fail(path.string(), ": is a directory, not a log");
  LogTextBuf text(path, options.max_text_bytes);
  std::istream in(&text);
  const std::string name = path.string();
  LineReader lines(in, name);
  try {
    // The format: floorcast's when the first line that is not blank or a comment is its
    // header. That line is pushed back and the reader starts there; the comments before it are
    // what CARMEN counts as skipped.
    std::size_t comments = 0;
    std::string_view line;
    std::vector<std::string_view> f;
    bool floorcast = false;
    while (lines.next(line)) {
      split(line, f);
      if (f.empty()) continue;
      if (f[0][0] == '#') {
        ++comments;
        continue;
      }
      floorcast = f[0] == "floorcast-log";
      lines.push_back();
      break;
    }
    if (!text.error().empty()) core::fail(text.error());
    Log log = floorcast ? floorcast_lines(lines) : carmen_lines(lines, options.carmen_no_return_m);
    if (!floorcast) log.skipped_lines += comments;
    if (!text.error().empty()) core::fail(text.error());
    return log;
  } catch (const core::Error&) {
    // A log cut by the cap (or a read error) ends mid-line; say why rather than what the
    // broken last line lacks.
    if (!text.error().empty()) core::fail(text.error());
    throw;
  }
}

Log read_log_file(const std::filesystem::path& path, double carmen_no_return_m) {
  LogReadOptions o;
  o.carmen_no_return_m = carmen_no_return_m;
  return read_log_file(path, o);
}

std::string read_log_text(const std::filesystem::path& path, std::uint64_t max_text_bytes) {
  if (max_text_bytes < 1)
    core::fail(path.string(), ": the cap on a log's size must be at least 1 byte");
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec))
    core::fail(path.string(), ": is a directory, not a log");
  LogTextBuf text(path, max_text_bytes);
  std::string out;
  char buf[1 << 16];
  std::istream in(&text);
  while (in.read(buf, sizeof buf) || in.gcount() > 0) out.append(buf, std::size_t(in.gcount()));
  if (!text.error().empty()) core::fail(text.error());
  return out;
}

core::Pose2 odometry_at(const std::vector<OdometryRecord>& odo, core::TimePoint t) {
  if (odo.empty()) core::fail("odometry_at: the log has no odometry");
  if (t <= odo.front().stamp) return odo.front().pose;
  if (t >= odo.back().stamp) return odo.back().pose;
  const auto it =
      std::upper_bound(odo.begin(), odo.end(), t,
                       [](core::TimePoint v, const OdometryRecord& o) { return v < o.stamp; });
  const OdometryRecord& b = *it;
  const OdometryRecord& a = *(it - 1);
  const double s =
      b.stamp > a.stamp ? core::to_seconds(t - a.stamp) / core::to_seconds(b.stamp - a.stamp) : 0.0;
  return {a.pose.x + s * (b.pose.x - a.pose.x), a.pose.y + s * (b.pose.y - a.pose.y),
          core::wrap_angle(a.pose.theta + s * core::angle_diff(b.pose.theta, a.pose.theta))};
}

}  // namespace floorcast::logs

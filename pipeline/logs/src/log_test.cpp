#include "floorcast/logs/log.hpp"

#include <gtest/gtest.h>
#include <zlib.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <sstream>

#include "floorcast/core/error.hpp"
#include "floorcast/core/file_io.hpp"
#include "floorcast/testing/testing.hpp"

namespace floorcast::logs {
namespace {

std::string flaser(int n, double r, const char* ts, const char* logger_ts, double x = 1,
                   double y = 2) {
  std::ostringstream s;
  s << "FLASER " << n;
  for (int i = 0; i < n; ++i) s << " " << (i == 0 ? 81.83 : r);
  s << " " << x << " " << y << " 0.5 " << x + 0.1 << " " << y << " 0.5 " << ts << " host "
    << logger_ts << "\n";
  return s.str();
}

TEST(Carmen, ReadsTheQuirks) {
  std::istringstream in(
      "# message formats defined: PARAM SYNC ODOM FLASER\n"
      "PARAM robot_frontlaser_offset 0.0 nohost 0\n"
      "ODOM 0.5 0.25 -0.1 0.3 0.01 0 12.5 pippo 12.5\n" +
      flaser(180, 2.0, "13.0", "13.0") + "NEFF 15\n" + flaser(360, 3.0, "14.5", "14.5") +
      flaser(361, 4.0, "1.13486e+09", "1134860001.25") + flaser(181, 1.5, "15.5", "15.5") +
      "SYNC whatever\n");
  const Log log = read_carmen(in, "t.log");
  EXPECT_EQ(log.format, "carmen");
  ASSERT_EQ(log.odometry.size(), 1u);
  EXPECT_EQ(log.odometry[0].stamp, core::time_at(12.5));
  EXPECT_DOUBLE_EQ(log.odometry[0].pose.x, 0.5);
  ASSERT_EQ(log.scans.size(), 4u);
  EXPECT_EQ(log.skipped_lines, 4u);  // comment, PARAM, NEFF, SYNC
  const double deg = std::numbers::pi / 180;
  // 180 beams: 1 degree from -90 (to +89).
  EXPECT_EQ(log.scans[0].ranges.size(), 180u);
  EXPECT_NEAR(log.scans[0].angle_min_rad, -90 * deg, 1e-12);
  EXPECT_NEAR(log.scans[0].angle_increment_rad, 1 * deg, 1e-12);
  EXPECT_EQ(log.scans[0].ranges[0], 0.0f);  // 81.83 = no return
  EXPECT_FLOAT_EQ(log.scans[0].ranges[1], 2.0f);
  ASSERT_TRUE(log.scans[0].reference && log.scans[0].odometry);
  EXPECT_DOUBLE_EQ(log.scans[0].reference->y, 2.0);
  EXPECT_DOUBLE_EQ(log.scans[0].odometry->x, 1.1);
  EXPECT_EQ(log.scans[0].stamp, core::time_at(13.0));
  // 360: half degrees from -90 to +89.5; 361 and 181 include both ends.
  EXPECT_NEAR(log.scans[1].angle_increment_rad, 0.5 * deg, 1e-12);
  EXPECT_NEAR(log.scans[2].angle_increment_rad, 0.5 * deg, 1e-12);
  EXPECT_NEAR(log.scans[2].angle_min_rad + 360 * log.scans[2].angle_increment_rad, 90 * deg, 1e-12);
  EXPECT_NEAR(log.scans[3].angle_increment_rad, 1 * deg, 1e-12);
  // A coarse exponent-form ipc timestamp yields to the finer logger timestamp.
  EXPECT_EQ(log.scans[2].stamp, core::time_at(1134860001.25));
}

TEST(Carmen, ReadsRobotLaser1) {
  std::istringstream in(
      "ROBOTLASER1 0 -1.5707963 3.1415927 0.0174533 50 0.01 0 3 1.0 2.0 60.0 2 5 6 "
      "1 2 0.1 1.5 2.5 0.2 0.3 0.0 0.5 0.5 0 100.25 host 100.25\n");
  const Log log = read_carmen(in, "r.log");
  ASSERT_EQ(log.scans.size(), 1u);
  const auto& s = log.scans[0];
  EXPECT_NEAR(s.angle_min_rad, -1.5707963, 1e-9);
  EXPECT_NEAR(s.angle_increment_rad, 0.0174533, 1e-9);
  ASSERT_EQ(s.ranges.size(), 3u);
  EXPECT_EQ(s.ranges[2], 0.0f);  // beyond the laser's maximum range (50 m)
  EXPECT_DOUBLE_EQ(s.reference->x, 1.5);
  EXPECT_NEAR(s.reference->theta, 0.2, 1e-12);
  EXPECT_EQ(s.stamp, core::time_at(100.25));
}

TEST(Carmen, ErrorsNameLineAndField) {
  auto error_of = [](const std::string& text) {
    std::istringstream in(text);
    try {
      read_carmen(in, "bad.log");
    } catch (const core::Error& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_NE(error_of("ODOM 1 2\n").find("bad.log:1"), std::string::npos);
  EXPECT_NE(error_of("# c\nODOM 1 2 x 0 0 0 1 h 1\n").find("bad.log:2: ODOM: field theta"),
            std::string::npos);
  EXPECT_NE(error_of("FLASER 5 1 2\n").find("4 fields, expected 16"), std::string::npos);
  EXPECT_NE(error_of("FLASER 1e12 1\n").find("num_readings"), std::string::npos);
  EXPECT_NE(error_of("FLASER 2 1 -2 0 0 0 0 0 0 1 h 1\n").find("negative"), std::string::npos);
}

// A count that disagrees with the values present is refused, naming file, line and the count:
// before, a FLASER count of 100 with 180 ranges read 80 ranges as pose and time.
TEST(Carmen, RefusesACountThatDisagreesWithTheFields) {
  auto error_of = [](const std::string& text) {
    std::istringstream in(text);
    try {
      read_carmen(in, "bad.log");
    } catch (const core::Error& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  std::string line = flaser(180, 2.0, "13.0", "13.0");
  line.replace(0, 10, "FLASER 100");
  const std::string e = error_of("# c\n" + line);
  EXPECT_NE(e.find("bad.log:2: FLASER: 191 fields, expected 111 (num_readings = 100"),
            std::string::npos)
      << e;
  // One value too many or too few, and a count one too small.
  EXPECT_NE(error_of("FLASER 2 1 2 0 0 0 0 0 0 1 h 1 7\n").find("14 fields, expected 13"),
            std::string::npos);
  EXPECT_NE(error_of("FLASER 2 1 2 0 0 0 0 0 0 1 h\n").find("12 fields, expected 13"),
            std::string::npos);
  EXPECT_NE(error_of("FLASER 1 1 2 0 0 0 0 0 0 1 h 1\n").find("13 fields, expected 12"),
            std::string::npos);
  EXPECT_NE(error_of("RLASER 3 1 2 0 0 0 0 0 0 1 h 1\n").find("RLASER: 13 fields, expected 14"),
            std::string::npos);
  // ROBOTLASER1: the range count (3 -> 2) and the remission count (2 -> 3) are both checked.
  const std::string rl =
      "ROBOTLASER1 0 -1.5707963 3.1415927 0.0174533 50 0.01 0 3 1.0 2.0 60.0 2 5 6 "
      "1 2 0.1 1.5 2.5 0.2 0.3 0.0 0.5 0.5 0 100.25 host 100.25\n";
  std::string fewer = rl;
  fewer.replace(fewer.find(" 0 3 1.0"), 8, " 0 2 1.0");
  // (the field after the 2 ranges, 60.0, is now read as the remission count)
  EXPECT_NE(error_of(fewer).find("ROBOTLASER1: 29 fields, expected 86 (num_readings = 2"),
            std::string::npos)
      << error_of(fewer);
  std::string more_rem = rl;
  more_rem.replace(more_rem.find(" 2 5 6"), 6, " 3 5 6");
  EXPECT_NE(error_of(more_rem).find("expected 30"), std::string::npos) << error_of(more_rem);
  EXPECT_NE(error_of("ODOM 0.5 0.25 -0.1 0.3 0.01 0 12.5 pippo 12.5 9\n")
                .find("ODOM: 11 fields, expected 10"),
            std::string::npos);
  EXPECT_EQ(error_of(rl), "no error");
}

// CARMEN logs are read with their stamps as they are (the Intel and CSAIL logs repeat and
// step back); the reader counts and locates both for the commands' note.
TEST(Carmen, CountsRepeatedAndBackwardStamps) {
  std::istringstream in(flaser(4, 1.0, "10.0", "10.0") + flaser(4, 1.0, "10.0", "10.0") +
                        "ODOM 0 0 0 0 0 0 5.0 h 5.0\n" + flaser(4, 1.0, "12.0", "12.0") +
                        flaser(4, 1.0, "11.5", "11.5") + flaser(4, 1.0, "13.0", "13.0"));
  const Log log = read_carmen(in, "t.log");
  ASSERT_EQ(log.scans.size(), 5u);
  EXPECT_EQ(log.scan_time.records, 5u);
  EXPECT_EQ(log.scan_time.repeated, 1u);
  EXPECT_EQ(log.scan_time.repeated_lines, std::vector<std::size_t>{2});
  EXPECT_EQ(log.scan_time.backwards, 1u);
  EXPECT_EQ(log.scan_time.backwards_lines, std::vector<std::size_t>{5});
  EXPECT_EQ(log.scan_time.largest_step_back, core::seconds(0.5));
  const std::string note = time_order_note(log, "t.log");
  EXPECT_NE(note.find("t.log: 1 of 5 scans repeat the previous stamp (line 2)"), std::string::npos)
      << note;
  EXPECT_NE(note.find("1 of 5 scans step back in time (by up to 0.5 s; line 5)"), std::string::npos)
      << note;
  std::istringstream clean(flaser(4, 1.0, "10.0", "10.0") + flaser(4, 1.0, "11.0", "11.0"));
  EXPECT_EQ(time_order_note(read_carmen(clean, "c.log"), "c.log"), "");
  // Only the first few lines are listed.
  std::string same;
  for (int i = 0; i < 9; ++i) same += flaser(2, 1.0, "1.13486e+09", "1.13486e+09");
  std::istringstream csail(same);
  const Log c = read_carmen(csail, "csail.log");
  EXPECT_EQ(c.scan_time.repeated, 8u);
  EXPECT_NE(time_order_note(c, "csail.log")
                .find("8 of 9 scans repeat the previous stamp (line 2, 3, 4, 5, 6, ...)"),
            std::string::npos)
      << time_order_note(c, "csail.log");
}

TEST(Logs, AcceptsAByteOrderMark) {
  std::istringstream carmen("\xEF\xBB\xBFODOM 0.5 0.25 -0.1 0.3 0.01 0 12.5 pippo 12.5\n");
  EXPECT_EQ(read_carmen(carmen, "b.log").odometry.size(), 1u);
  std::istringstream own(
      "\xEF\xBB\xBF"
      "floorcast-log 1\nODOM 1 0 0 0 0 0\n");
  EXPECT_EQ(read_floorcast_log(own, "b.log").odometry.size(), 1u);
  testing::TempDir dir;
  {
    std::ofstream f(dir / "bom.log", std::ios::binary);
    f << "\xEF\xBB\xBF"
         "floorcast-log 1\nODOM 1 0 0 0 0 0\n";
  }
  const Log log = read_log_file(dir / "bom.log");
  EXPECT_EQ(log.format, "floorcast");
  EXPECT_EQ(log.odometry.size(), 1u);
  // Only before the first line: elsewhere it is part of the message type (here an unknown one,
  // which CARMEN readers skip).
  std::istringstream late("ODOM 0 0 0 0 0 0 1 h 1\n\xEF\xBB\xBFODOM 0 0 0 0 0 0 2 h 2\n");
  const Log l = read_carmen(late, "b.log");
  EXPECT_EQ(l.odometry.size(), 1u);
  EXPECT_EQ(l.skipped_lines, 1u);
}

TEST(Logs, RefusesALineLongerThanTheCap) {
  std::istringstream in("ODOM 0 0 0 0 0 0 1 h 1\n" + std::string(kMaxLineBytes + 10, '1'));
  try {
    read_carmen(in, "long.log");
    ADD_FAILURE() << "accepted";
  } catch (const core::Error& e) {
    EXPECT_NE(std::string(e.what()).find("long.log:2: line longer than 8 MiB"), std::string::npos)
        << e.what();
  }
  // A line of exactly the cap is read.
  std::istringstream edge(std::string(kMaxLineBytes - 1, '#') + "\n");
  EXPECT_EQ(read_carmen(edge, "edge.log").skipped_lines, 1u);
}

void write_gzip(const std::filesystem::path& path, const std::string& chunk, std::size_t times) {
  gzFile gz = gzopen(path.c_str(), "wb9");
  ASSERT_TRUE(gz);
  for (std::size_t i = 0; i < times; ++i) gzwrite(gz, chunk.data(), unsigned(chunk.size()));
  gzclose(gz);
}

// A gzip file that inflates far beyond its size (before: a 14 MB file inflating to 3 GB reached
// 2.1 GB resident, then std::bad_alloc): the text is capped as it streams in.
TEST(Logs, CapsTheInflatedText) {
  testing::TempDir dir;
  const std::string line = "ODOM 0.5 0.25 -0.1 0.3 0.01 0 12.5 pippo 12.5\n";
  write_gzip(dir / "bomb.log.gz", line, (3u << 20) / line.size());  // 3 MiB of text
  EXPECT_LT(std::filesystem::file_size(dir / "bomb.log.gz"), 100u << 10);
  LogReadOptions o;
  o.max_text_bytes = std::uint64_t{1} << 20;
  try {
    read_log_file(dir / "bomb.log.gz", o);
    ADD_FAILURE() << "accepted";
  } catch (const core::Error& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find((dir / "bomb.log.gz").string() + ": inflates to more than 1 MiB of text"),
              std::string::npos)
        << m;
    EXPECT_NE(m.find("--max-log-mib"), std::string::npos) << m;
  }
  o.max_text_bytes = std::uint64_t{4} << 20;
  EXPECT_EQ(read_log_file(dir / "bomb.log.gz", o).odometry.size(), (3u << 20) / line.size());
  // A plain file is capped the same way.
  {
    std::ofstream f(dir / "big.log", std::ios::binary);
    for (std::size_t i = 0; i < (2u << 20) / line.size(); ++i) f << line;
  }
  o.max_text_bytes = std::uint64_t{1} << 20;
  try {
    read_log_file(dir / "big.log", o);
    ADD_FAILURE() << "accepted";
  } catch (const core::Error& e) {
    EXPECT_NE(std::string(e.what()).find("big.log: holds more than 1 MiB of text"),
              std::string::npos)
        << e.what();
  }
  // Zeros without a newline: the line cap refuses them after 8 MiB, not 3 GB.
  write_gzip(dir / "zeros.log.gz", std::string(1 << 20, '0'), 16);
  EXPECT_THROW(read_log_file(dir / "zeros.log.gz"), core::Error);
}

// read_log_text (floorcast noisy-log rewrites a log line by line): the bytes as they are, a
// .gz inflated, the same cap and message as read_log_file.
TEST(Logs, ReadsALogsTextByteForByte) {
  testing::TempDir dir;
  const std::string text = "# comment\r\nODOM 0 0 0 0 0 0 1.0 h 1.0\n\tlast line without newline";
  {
    std::ofstream f(dir / "x.log", std::ios::binary);
    f << text;
  }
  write_gzip(dir / "x.log.gz", text, 1);
  EXPECT_EQ(read_log_text(dir / "x.log"), text);
  EXPECT_EQ(read_log_text(dir / "x.log.gz"), text);
  const std::string line = "ODOM 0.5 0.25 -0.1 0.3 0.01 0 12.5 pippo 12.5\n";
  write_gzip(dir / "bomb.log.gz", line, (2u << 20) / line.size());
  try {
    read_log_text(dir / "bomb.log.gz", std::uint64_t{1} << 20);
    ADD_FAILURE() << "accepted";
  } catch (const core::Error& e) {
    EXPECT_NE(std::string(e.what()).find("bomb.log.gz: inflates to more than 1 MiB of text"),
              std::string::npos)
        << e.what();
  }
  EXPECT_THROW(read_log_text(dir / "missing.log"), core::Error);
  EXPECT_THROW(read_log_text(dir.path()), core::Error);  // a directory
}

TEST(Logs, RefusesATruncatedGzipAndAMissingFile) {
  testing::TempDir dir;
  std::string text;
  for (int i = 0; i < 2000; ++i)
    text += core::str_cat("ODOM ", i, " 0 0 0 0 0 ", i, " h ", i, "\n");
  write_gzip(dir / "x.log.gz", text, 1);
  std::string bytes = core::read_file(dir / "x.log.gz");
  {
    std::ofstream f(dir / "cut.log.gz", std::ios::binary);
    f << bytes.substr(0, bytes.size() / 2);
  }
  try {
    read_log_file(dir / "cut.log.gz");
    ADD_FAILURE() << "accepted";
  } catch (const core::Error& e) {
    EXPECT_NE(std::string(e.what()).find("cut.log.gz: gzip: "), std::string::npos) << e.what();
  }
  EXPECT_THROW(read_log_file(dir / "none.log"), core::Error);
  EXPECT_THROW(read_log_file(dir.path()), core::Error);
  EXPECT_EQ(read_log_file(dir / "x.log.gz").odometry.size(), 2000u);
}

TEST(FloorcastLog, RefusesStampsGoingBackwards) {
  auto error_of = [](const std::string& text) {
    std::istringstream in(text);
    try {
      read_floorcast_log(in, "f.log");
    } catch (const core::Error& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  const std::string e =
      error_of("floorcast-log 1\nODOM 2 0 0 0 0 0\nSCAN 1 0 0.1 1 1\nODOM 1.5 0 0 0 0 0\n");
  EXPECT_NE(
      e.find("f.log:4: ODOM: t = 1.5 s is earlier than the previous ODOM's t = 2 s at line 2"),
      std::string::npos)
      << e;
  EXPECT_NE(error_of("floorcast-log 1\nSCAN 2 0 0.1 1 1\nSCAN 1 0 0.1 1 1\n").find("f.log:3: SCAN"),
            std::string::npos);
  EXPECT_NE(error_of("floorcast-log 1\nCMD 2 0 0\nCMD 1 0 0\n").find("f.log:3: CMD"),
            std::string::npos);
  // Kinds are ordered each on its own, and equal stamps are counted, not refused.
  std::istringstream in(
      "floorcast-log 1\nODOM 2 0 0 0 0 0\nSCAN 1 0 0.1 1 1\nSCAN 1 0 0.1 1 1\nODOM 2 0 0 0 0 0\n");
  const Log log = read_floorcast_log(in, "f.log");
  EXPECT_EQ(log.scan_time.repeated, 1u);
  EXPECT_EQ(log.odometry_time.repeated, 1u);
  const std::string note = time_order_note(log, "f.log");
  EXPECT_NE(note.find("1 of 2 scans repeat the previous stamp (line 4); 1 of 2 ODOM records"),
            std::string::npos)
      << note;
  // Exact field counts.
  EXPECT_NE(
      error_of("floorcast-log 1\nODOM 1 0 0 0 0 0 9\n").find("f.log:2: ODOM: 8 fields, expected 7"),
      std::string::npos);
  EXPECT_NE(error_of("floorcast-log 1\nCMD 1 0\n").find("CMD: 3 fields, expected 4"),
            std::string::npos);
}

TEST(FloorcastLog, RoundTrips) {
  Log log;
  log.odometry.push_back({core::time_at(1.0), {0.1, 0.2, 0.3}, 0.2, 0.1});
  log.odometry.push_back({core::time_at(2.0), {0.3, 0.2, -3.0}, 0.2, -0.1});
  ScanRecord s;
  s.stamp = core::time_at(1.5);
  s.angle_min_rad = 0;
  s.angle_increment_rad = 2 * std::numbers::pi / 4;
  s.ranges = {1.0f, 0.0f, 2.5f, 3.25f};
  s.reference = core::Pose2{4, 5, 0.25};
  log.scans.push_back(s);
  s.stamp = core::time_at(1.8);
  s.reference.reset();
  log.scans.push_back(s);
  HazardRecord h;
  h.stamp = core::time_at(1.6);
  h.bump_left = true;
  h.cliff_front_right = true;
  log.hazards.push_back(h);
  log.estimates.push_back({core::time_at(1.7), {4, 5, 0.25}, 0.01, 0.001, 0.02, 0.003, 0.25});
  log.commands.push_back({core::time_at(1.75), 0.25, -0.5});
  log.modules.push_back({core::time_at(1.0), 3});
  std::ostringstream out;
  write_floorcast_log(out, log);
  std::istringstream in(out.str());
  const Log back = read_floorcast_log(in, "x");
  EXPECT_EQ(back.commands, log.commands);
  EXPECT_EQ(back.modules, log.modules);
  EXPECT_EQ(back.format, "floorcast");
  ASSERT_EQ(back.odometry.size(), 2u);
  EXPECT_DOUBLE_EQ(back.odometry[1].pose.theta, -3.0);
  ASSERT_EQ(back.scans.size(), 2u);
  EXPECT_EQ(back.scans[0].ranges, log.scans[0].ranges);
  EXPECT_NEAR(back.scans[0].angle_increment_rad, s.angle_increment_rad, 1e-9);
  ASSERT_TRUE(back.scans[0].reference);
  EXPECT_DOUBLE_EQ(back.scans[0].reference->theta, 0.25);
  EXPECT_FALSE(back.scans[1].reference);
  ASSERT_EQ(back.hazards.size(), 1u);
  EXPECT_EQ(back.hazards[0], h);
  ASSERT_EQ(back.estimates.size(), 1u);
  EXPECT_DOUBLE_EQ(back.estimates[0].lost, 0.25);
  EXPECT_DOUBLE_EQ(back.estimates[0].var_theta, 0.003);
  // Files: written atomically, read back by read_log_file (format detected by the header).
  testing::TempDir dir;
  write_floorcast_log_file(dir / "a.log", log);
  EXPECT_EQ(read_log_file(dir / "a.log").scans.size(), 2u);
  EXPECT_EQ(back.scans[1].stamp, core::time_at(1.8));  // to the microsecond the format keeps
}

// The streaming writer writes exactly what the whole-log writer writes for records in time
// order, and its file appears only on commit().
TEST(FloorcastLog, StreamsRecordsAsTheyCome) {
  Log log;
  log.odometry.push_back({core::time_at(10.0), {0.1, 0.2, 0.3}, 0.2, 0.1});
  ScanRecord s;
  s.stamp = core::time_at(10.25);
  s.angle_min_rad = -1;
  s.angle_increment_rad = 0.5;
  s.ranges = {1.0f, 0.0f, 2.5f, 3.25f, 4.0f};
  s.reference = core::Pose2{1, 2, 0.5};
  log.scans.push_back(s);
  log.estimates.push_back({core::time_at(10.3), {1, 2, 0.5}, 0.01, 0, 0.02, 0.003, 0.1});
  std::ostringstream whole;
  write_floorcast_log(whole, log);
  testing::TempDir dir;
  {
    LogFileWriter w(dir / "run.log");
    w.records().write(log.odometry[0]);
    w.records().write(log.scans[0]);
    w.records().write(log.estimates[0]);
    EXPECT_FALSE(std::filesystem::exists(dir / "run.log"));
    w.commit();
  }
  std::ifstream in(dir / "run.log");
  std::stringstream streamed;
  streamed << in.rdbuf();
  EXPECT_EQ(streamed.str(), whole.str());
  {
    LogFileWriter w(dir / "aborted.log");  // never committed: no file, no temporary left
    w.records().write(log.odometry[0]);
  }
  EXPECT_FALSE(std::filesystem::exists(dir / "aborted.log"));
  EXPECT_EQ(testing::count_files(dir.path()), 1);
  EXPECT_THROW(LogFileWriter(dir / "missing-dir" / "x.log"), core::Error);
}

TEST(FloorcastLog, RefusesBadInput) {
  auto bad = [](const std::string& text, const std::string& want) {
    std::istringstream in(text);
    try {
      read_floorcast_log(in, "f.log");
      ADD_FAILURE() << "accepted: " << text;
    } catch (const core::Error& e) {
      EXPECT_NE(std::string(e.what()).find(want), std::string::npos) << e.what();
    }
  };
  bad("", "header");
  bad("floorcast-log 2\n", "version 2");
  bad("floorcast-log 1\nSCAN 1 0 0.1 3 1 2\n", "f.log:2: SCAN: 2 ranges, field n says 3");
  bad("floorcast-log 1\nREF 1 0 0 0\n", "REF must follow");
  bad("floorcast-log 1\nHAZARD 1 0 2 0 0 0 0 0 0\n", "bump_right");
  bad("floorcast-log 1\nWHAT 1\n", "unknown record type");
}

TEST(Logs, ReadsGzipAndInterpolatesOdometry) {
  testing::TempDir dir;
  const std::string text = "ODOM 0 0 0 0 0 0 1.0 h 1.0\nODOM 1 0 3.0 0 0 0 2.0 h 2.0\n";
  gzFile gz = gzopen((dir / "x.log.gz").c_str(), "wb");
  ASSERT_TRUE(gz);
  gzwrite(gz, text.data(), unsigned(text.size()));
  gzclose(gz);
  const Log log = read_log_file(dir / "x.log.gz");
  ASSERT_EQ(log.odometry.size(), 2u);
  const core::Pose2 mid = odometry_at(log.odometry, core::time_at(1.5));
  EXPECT_DOUBLE_EQ(mid.x, 0.5);
  // Heading along the shorter arc: 0 -> 3.0 rad.
  EXPECT_NEAR(mid.theta, 1.5, 1e-12);
  EXPECT_DOUBLE_EQ(odometry_at(log.odometry, core::time_at(0.0)).x, 0.0);
  EXPECT_DOUBLE_EQ(odometry_at(log.odometry, core::time_at(9.0)).x, 1.0);
  EXPECT_THROW(odometry_at({}, core::time_at(1.0)), core::Error);
}

// The real log, when present: 910 FLASER scans of 180 beams, 14,541 ODOM lines.
TEST(Logs, ReadsTheIntelLog) {
  FLOORCAST_DATASET_OR_SKIP(path, "logs/intel-corrected.log.gz");
  const Log log = read_log_file(path);
  EXPECT_EQ(log.scans.size(), 910u);
  EXPECT_EQ(log.odometry.size(), 14541u);
  EXPECT_EQ(log.scans[0].ranges.size(), 180u);
  EXPECT_EQ(log.skipped_lines, 2u + 2u + 910u);  // comments, PARAM, NEFF
  // Its scan stamps step back four times (docs/log-format.md "Time order").
  EXPECT_EQ(log.scan_time.backwards, 4u);
  EXPECT_EQ(log.scan_time.backwards_lines, (std::vector<std::size_t>{5647, 10805, 11190, 12936}));
  EXPECT_EQ(log.scan_time.repeated, 0u);
}

// The CSAIL log prints every stamp as 1.13486e+09: read, with the repeats counted.
TEST(Logs, ReadsTheCsailLog) {
  FLOORCAST_DATASET_OR_SKIP(path, "logs/csail-corrected.log.gz");
  const Log log = read_log_file(path);
  EXPECT_EQ(log.scans.size(), 406u);
  EXPECT_EQ(log.scans[0].ranges.size(), 361u);
  EXPECT_EQ(log.scan_time.repeated, 404u);
  EXPECT_EQ(log.scan_time.backwards, 0u);
}

}  // namespace
}  // namespace floorcast::logs

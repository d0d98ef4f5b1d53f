#include "floorcast/replay/noisy_log.hpp"

#include <gtest/gtest.h>
#include <zlib.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <functional>
#include <sstream>
#include <string>
#include <vector>

#include "floorcast/core/error.hpp"
#include "floorcast/core/file_io.hpp"
#include "floorcast/io/scan.hpp"
#include "floorcast/replay/log_sources.hpp"
#include "floorcast/replay/replay.hpp"
#include "floorcast/replay_testing/synthetic_log.hpp"
#include "floorcast/replay_testing/table_file.hpp"
#include "floorcast/testing/testing.hpp"

namespace floorcast::replay {
namespace {

using testing::drive_carmen_text;
using testing::drive_log;
using testing::small_room;

std::vector<std::string> lines_of(const std::string& text) {
  std::vector<std::string> out;
  std::istringstream in(text);
  for (std::string l; std::getline(in, l);) out.push_back(l);
  return out;
}

std::vector<std::string> fields_of(const std::string& line) {
  std::vector<std::string> out;
  std::istringstream in(line);
  for (std::string w; in >> w;) out.push_back(w);
  return out;
}

std::string message_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const core::Error& e) {
    return e.what();
  }
  return "(no error)";
}

// What replay --odometry reference feeds the filter, scan by scan: the oracle the rewritten
// fields are checked against.
std::vector<core::Pose2> replay_odometry(const logs::Log& log, const mcl::MotionConfig& noise,
                                         std::uint64_t seed) {
  LogScanSource scans(log, 0, log.scans.size());
  ReferenceOdometry odometry(scans, noise, seed);
  io::Scan scan;
  std::vector<core::Pose2> out;
  while (scans.next(core::TimePoint{}, scan)) out.push_back(odometry.poll().odometry);
  return out;
}

TEST(NoisyLog, ReplacesTheScansOdometryFieldsAndKeepsEveryOtherByte) {
  const std::string original = drive_carmen_text(drive_log(small_room()));
  // Spacing and line ends a hand-edited log may have: a tab, a double space, a CRLF line, no
  // newline after the last line.
  std::string text = original;
  text.replace(text.find("FLASER 180 "), 11, "FLASER\t180  ");
  text.insert(text.find("\nPARAM") + 1, "# a CRLF comment\r\n");
  text.pop_back();
  const NoisyLogResult r = noisy_carmen_log(text, "drive.log", default_odometry_noise(), 7);
  EXPECT_EQ(r.scans, 60u);
  const auto in = lines_of(text), out = lines_of(r.text);
  ASSERT_EQ(in.size(), out.size());
  EXPECT_EQ(r.lines, in.size());
  EXPECT_NE(r.text.back(), '\n');  // the last line as it was, without a line end
  EXPECT_NE(r.text.find("FLASER\t180  "), std::string::npos);
  EXPECT_NE(r.text.find("# a CRLF comment\r\n"), std::string::npos);
  std::size_t scan_lines = 0;
  for (std::size_t i = 0; i < in.size(); ++i) {
    const auto a = fields_of(in[i]), b = fields_of(out[i]);
    if (a.empty() || a[0] != "FLASER") {
      EXPECT_EQ(in[i], out[i]) << "line " << i + 1;
      continue;
    }
    ++scan_lines;
    ASSERT_EQ(a.size(), b.size());
    for (std::size_t k = 0; k < a.size(); ++k)
      if (k < 185 || k > 187) {
        EXPECT_EQ(a[k], b[k]) << "line " << i + 1 << " field " << k;
      }
  }
  EXPECT_EQ(scan_lines, 60u);

  // Read back, each scan carries the odometry the replay would have synthesised (the reader
  // wraps theta once more, so within a few ulps), and its reference is untouched.
  std::istringstream was(text), now(r.text);
  const logs::Log before = logs::read_carmen(was, "in"), after = logs::read_carmen(now, "out");
  const auto expected = replay_odometry(before, default_odometry_noise(), 7);
  ASSERT_EQ(after.scans.size(), expected.size());
  double largest_noise_m = 0;
  for (std::size_t i = 0; i < expected.size(); ++i) {
    EXPECT_EQ(after.scans[i].reference->x, before.scans[i].reference->x);
    EXPECT_EQ(after.scans[i].reference->theta, before.scans[i].reference->theta);
    EXPECT_EQ(after.scans[i].odometry->x, expected[i].x);
    EXPECT_EQ(after.scans[i].odometry->y, expected[i].y);
    EXPECT_NEAR(after.scans[i].odometry->theta, expected[i].theta, 1e-15);
    EXPECT_EQ(after.scans[i].ranges, before.scans[i].ranges);
    EXPECT_EQ(after.scans[i].stamp, before.scans[i].stamp);
    // The synthetic odometry starts at 0, 0, 0 and drifts from the reference path (in that
    // frame) by the noise.
    const core::Pose2 ideal = before.scans.front().reference->between(*before.scans[i].reference);
    largest_noise_m =
        std::max(largest_noise_m, std::hypot(expected[i].x - ideal.x, expected[i].y - ideal.y));
  }
  EXPECT_GT(largest_noise_m, 0.02);  // the noise is there: the odometry is not the reference
  EXPECT_EQ(after.odometry.size(), before.odometry.size());

  // A byte-order mark before a first line that is a scan stays, and the fields after it are
  // found where the reader finds them.
  const std::string flaser =
      in[std::size_t(std::find_if(in.begin(), in.end(),
                                  [](const auto& l) { return l.starts_with("FLASER 180 "); }) -
                     in.begin())];
  const std::string bom = "\xEF\xBB\xBF";
  const NoisyLogResult b =
      noisy_carmen_log(bom + flaser + "\n", "bom.log", default_odometry_noise(), 7);
  ASSERT_TRUE(b.text.starts_with(bom + "FLASER 180 ")) << b.text.substr(0, 20);
  const auto bf = fields_of(b.text.substr(bom.size()));
  EXPECT_EQ(bf[185], "0");  // the synthetic odometry starts at 0, 0, 0
  EXPECT_EQ(bf[187], "0");
  EXPECT_EQ(bf[184], fields_of(flaser)[184]);

  // Another seed, other odometry; the same seed, the same bytes.
  EXPECT_NE(noisy_carmen_log(text, "drive.log", default_odometry_noise(), 8).text, r.text);
  EXPECT_EQ(noisy_carmen_log(text, "drive.log", default_odometry_noise(), 7).text, r.text);
}

// The point of the tool: replay of the rewritten log with its own odometry is replay of the
// original with the synthetic odometry. The tracks as track.csv prints them (6 decimals) are
// equal; the doubles within 1e-9 (the reader's extra wrap of theta is an ulp).
TEST(NoisyLog, ReplayOfTheNoisyLogIsTheReplayWithReferenceOdometry) {
  const auto g = small_room();
  const mcl::testing::InMemoryTable t(g, 360, 12.0, 0.001);
  floorcast::testing::TempDir dir;
  testing::write_table_file(dir / "rays.h5", t);
  const artifacts::RayTable table = artifacts::RayTable::open(dir / "rays.h5");
  floorcast::testing::write_text(dir / "drive.log", drive_carmen_text(drive_log(g)));
  mcl::MotionConfig noise = default_odometry_noise();
  noise.alpha1 = 0.05;  // not the default, so that the options reach the rewrite
  NoisyLogOptions no;
  no.noise = noise;
  no.seed = 11;
  write_noisy_log(dir / "drive.log", dir / "noisy.log", no);

  ReplayOptions reference;
  reference.odometry = OdometrySource::Reference;
  reference.odometry_noise = noise;
  reference.odometry_seed = 11;
  const auto a = replay_log(logs::read_log_file(dir / "drive.log"), table.view(), reference);
  const auto b = replay_log(logs::read_log_file(dir / "noisy.log"), table.view(), ReplayOptions{});
  ASSERT_EQ(a.track.size(), 60u);
  ASSERT_EQ(a.track.size(), b.track.size());
  for (std::size_t i = 0; i < a.track.size(); ++i) {
    EXPECT_EQ(a.track[i].stamp, b.track[i].stamp);
    EXPECT_NEAR(a.track[i].pose.x, b.track[i].pose.x, 1e-9) << "row " << i;
    EXPECT_NEAR(a.track[i].pose.y, b.track[i].pose.y, 1e-9) << "row " << i;
    EXPECT_NEAR(a.track[i].pose.theta, b.track[i].pose.theta, 1e-9) << "row " << i;
  }
  logs::write_track_file(dir / "a.csv", a.track);
  logs::write_track_file(dir / "b.csv", b.track);
  EXPECT_EQ(core::read_file(dir / "a.csv"), core::read_file(dir / "b.csv"));
  // And the log's own odometry (noise-free here) gives another track: the test can tell.
  const auto c = replay_log(logs::read_log_file(dir / "drive.log"), table.view(), ReplayOptions{});
  double largest = 0;
  for (std::size_t i = 0; i < c.track.size(); ++i)
    largest = std::max(largest, std::abs(c.track[i].pose.x - b.track[i].pose.x));
  EXPECT_GT(largest, 1e-4);
}

TEST(NoisyLog, ReadsGzipLogsAsPlainOnes) {
  floorcast::testing::TempDir dir;
  const std::string text = drive_carmen_text(drive_log(small_room()));
  floorcast::testing::write_text(dir / "drive.log", text);
  gzFile gz = gzopen((dir / "drive.log.gz").c_str(), "wb");
  ASSERT_TRUE(gz);
  ASSERT_EQ(gzwrite(gz, text.data(), unsigned(text.size())), int(text.size()));
  gzclose(gz);
  const auto plain = write_noisy_log(dir / "drive.log", dir / "a.log", {});
  const auto zipped = write_noisy_log(dir / "drive.log.gz", dir / "b.log", {});
  EXPECT_EQ(core::read_file(dir / "a.log"), plain.text);
  EXPECT_EQ(core::read_file(dir / "b.log"), plain.text);
  EXPECT_EQ(zipped.text, plain.text);
}

TEST(NoisyLog, RefusesWhatItCannotRewriteNamingTheReason) {
  floorcast::testing::TempDir dir;
  const std::string text = drive_carmen_text(drive_log(small_room()));
  floorcast::testing::write_text(dir / "drive.log", text);
  const auto refused = [&](const std::function<void()>& f, const std::string& what) {
    const std::string m = message_of(f);
    EXPECT_NE(m.find(what), std::string::npos) << m;
  };
  // The output over the input (itself, or a link to it): the input would be lost.
  refused([&] { write_noisy_log(dir / "drive.log", dir / "drive.log", {}); },
          "would destroy the input");
  std::filesystem::create_symlink(dir / "drive.log", dir / "link.log");
  refused([&] { write_noisy_log(dir / "drive.log", dir / "link.log", {}); },
          "would destroy the input");
  EXPECT_EQ(core::read_file(dir / "drive.log"), text);
  refused([&] { write_noisy_log(dir / "drive.log", dir / "out.log.gz", {}); },
          "written as plain text");
  refused([&] { write_noisy_log(dir / "missing.log", dir / "out.log", {}); },
          "missing.log: no such file");
  // Noise replay would refuse too.
  NoisyLogOptions bad;
  bad.noise.alpha3 = -0.01;
  refused([&] { write_noisy_log(dir / "drive.log", dir / "out.log", bad); },
          "noisy-log: --odometry-noise alpha3");
  EXPECT_FALSE(std::filesystem::exists(dir / "out.log"));
  // Logs it cannot rewrite.
  const mcl::MotionConfig n = default_odometry_noise();
  refused([&] { noisy_carmen_log("# only\nODOM 0 0 0 0 0 0 1 h 1\n", "empty.log", n, 7); },
          "empty.log has no scans");
  refused([&] { noisy_carmen_log("# x\nfloorcast-log 1\nODOM 1 0 0 0 0 0\n", "own.log", n, 7); },
          "own.log is a floorcast log");
  // ROBOTLASER1 type start fov resolution max_range accuracy remission_mode, 3 ranges, no
  // remissions, laser and robot pose, tv rv forward side turn, stamps: a line the reader takes.
  std::string robotlaser = text + "ROBOTLASER1 0 -1.5708 3.14159 1.5708 81.9 0.01 0 3 1 1 1 0";
  for (int k = 0; k < 11; ++k) robotlaser += " 0";
  robotlaser += " 20 host 20\n";
  refused([&] { noisy_carmen_log(robotlaser, "rl.log", n, 7); },
          "rl.log:" + std::to_string(lines_of(text).size() + 1) + ": ROBOTLASER1");
  // What the reader refuses is refused with its file and line.
  refused([&] { noisy_carmen_log("FLASER 3 1 1 1 0 0 0 0 0\n", "short.log", n, 7); },
          "short.log:1: FLASER");
}

}  // namespace
}  // namespace floorcast::replay

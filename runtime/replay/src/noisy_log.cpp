#include "floorcast/replay/noisy_log.hpp"

#include <charconv>
#include <sstream>
#include <system_error>
#include <vector>

#include "floorcast/core/atomic_file.hpp"
#include "floorcast/core/error.hpp"
#include "floorcast/core/file_io.hpp"
#include "floorcast/io/scan.hpp"
#include "floorcast/replay/log_sources.hpp"

namespace floorcast::replay {
namespace {

constexpr std::string_view kBom = "\xEF\xBB\xBF";

// A field of a line: where it starts and how long it is, so that a rewrite can replace it and
// keep the bytes around it. Fields are split as logs::read_carmen splits them (space, tab, CR).
struct Field {
  std::size_t begin = 0, size = 0;
};

bool blank(char c) { return c == ' ' || c == '\t' || c == '\r'; }

void split(std::string_view line, std::vector<Field>& out) {
  out.clear();
  std::size_t i = 0;
  while (i < line.size()) {
    while (i < line.size() && blank(line[i])) ++i;
    const std::size_t j = i;
    while (i < line.size() && !blank(line[i])) ++i;
    if (i > j) out.push_back({j, i - j});
  }
}

// The shortest decimal (no exponent: CARMEN logs print none in poses) that parses back to `v`
// exactly, so the reader gets the double ReferenceOdometry produced.
std::string exact_decimal(double v) {
  char buf[512];
  const auto [end, ec] = std::to_chars(buf, buf + sizeof buf, v, std::chars_format::fixed);
  if (ec != std::errc()) core::fail("noisy-log: cannot print ", v);
  return std::string(buf, end);
}

// The noisy odometry of every scan: the replay's own sources, run over the whole log.
std::vector<core::Pose2> noisy_odometry(const logs::Log& log, const mcl::MotionConfig& noise,
                                        std::uint64_t seed) {
  LogScanSource scans(log, 0, log.scans.size());
  ReferenceOdometry odometry(scans, noise, seed);
  io::Scan scan;
  std::vector<core::Pose2> out;
  out.reserve(log.scans.size());
  while (scans.next(core::TimePoint{}, scan)) out.push_back(odometry.poll().odometry);
  return out;
}

}  // namespace

NoisyLogResult noisy_carmen_log(std::string_view text, std::string_view name,
                                const mcl::MotionConfig& noise, std::uint64_t seed) {
  noise.validate("noisy-log: --odometry-noise");
  // The format as read_log_file detects it: floorcast's when the first field that is not a
  // comment is its header.
  {
    std::istringstream in{std::string(text.substr(0, std::min<std::size_t>(text.size(), 4096)))};
    std::string word;
    while (in >> word) {
      if (word.starts_with(kBom)) word.erase(0, kBom.size());
      if (word.empty()) continue;
      if (word[0] == '#') {
        std::getline(in, word);
        continue;
      }
      if (word == "floorcast-log")
        core::fail("noisy-log: ", name,
                   " is a floorcast log: noisy-log rewrites CARMEN logs (replay --odometry "
                   "reference reads floorcast logs as they are)");
      break;
    }
  }
  std::istringstream in{std::string(text)};
  const logs::Log log = logs::read_carmen(in, name);
  if (log.scans.empty())
    core::fail("noisy-log: ", name, " has no scans (FLASER or RLASER lines) to rewrite");

  NoisyLogResult res;
  res.input_mount = derive_mount(log);
  std::vector<core::Pose2> odometry;  // computed once the lines have been checked
  std::vector<Field> f;
  // Two passes over the lines: the first refuses what cannot be rewritten before any noise is
  // drawn, the second writes.
  for (int pass = 0; pass < 2; ++pass) {
    std::size_t pos = 0, line_no = 0, scan = 0;
    while (pos < text.size()) {
      std::size_t eol = text.find('\n', pos);
      const std::size_t next = eol == std::string_view::npos ? text.size() : eol + 1;
      if (eol == std::string_view::npos) eol = text.size();
      std::string_view line = text.substr(pos, eol - pos);
      ++line_no;
      std::size_t offset = 0;  // of `line` in the line as it stands in the text
      if (line_no == 1 && line.starts_with(kBom)) {
        line.remove_prefix(kBom.size());
        offset = kBom.size();
      }
      split(line, f);
      const std::string_view type = f.empty() ? "" : line.substr(f[0].begin, f[0].size);
      if (type == "ROBOTLASER1")
        core::fail(name, ":", line_no,
                   ": ROBOTLASER1: its one robot pose is the scan's reference and its odometry "
                   "both, so a noisy copy would lose the reference; noisy-log rewrites FLASER and "
                   "RLASER lines only");
      if (pass == 1) {
        if (type == "FLASER" || type == "RLASER") {
          // FLASER n r1..rn x y theta odom_x odom_y odom_theta ...: read_carmen has checked the
          // counts, so the odometry fields are 2 + n + 3 .. 2 + n + 5.
          const std::size_t n = log.scans[scan].ranges.size();
          const core::Pose2& p = odometry[scan];
          const std::string value[3] = {exact_decimal(p.x), exact_decimal(p.y),
                                        exact_decimal(p.theta)};
          std::size_t kept = 0;  // bytes of `line` written so far
          res.text.append(text.substr(pos, offset));
          for (int k = 0; k < 3; ++k) {
            const Field& field = f[2 + n + 3 + std::size_t(k)];
            res.text.append(line.substr(kept, field.begin - kept));
            res.text.append(value[k]);
            kept = field.begin + field.size;
          }
          res.text.append(line.substr(kept));
          res.text.append(text.substr(eol, next - eol));  // the line end, if any
          ++scan;
        } else {
          res.text.append(text.substr(pos, next - pos));
        }
      } else if (type == "FLASER" || type == "RLASER") {
        ++scan;
      }
      pos = next;
      res.lines = line_no;
    }
    // read_carmen made one scan of each FLASER / RLASER line, in file order.
    if (scan != log.scans.size())
      core::fail("noisy-log: ", name, ": ", scan, " scan lines but ", log.scans.size(),
                 " scans read (a reader and rewriter disagreement: please report)");
    res.scans = scan;
    if (pass == 0) {
      odometry = noisy_odometry(log, noise, seed);
      res.text.reserve(text.size() + text.size() / 8);
    }
  }
  return res;
}

NoisyLogResult write_noisy_log(const std::filesystem::path& in, const std::filesystem::path& out,
                               const NoisyLogOptions& o) {
  o.noise.validate("noisy-log: --odometry-noise");
  if (out.extension() == ".gz")
    core::fail("noisy-log: --out ", out.string(),
               ": the log is written as plain text (carmen2rawlog reads plain text); name it "
               "without .gz");
  if (!std::filesystem::exists(in)) core::fail("noisy-log: --log ", in.string(), ": no such file");
  core::refuse_output_over_input(out, "--out", {in});
  const std::string text = logs::read_log_text(in, o.max_text_bytes);
  NoisyLogResult res = noisy_carmen_log(text, in.string(), o.noise, o.seed);
  core::write_file_atomically(out, res.text);
  return res;
}

}  // namespace floorcast::replay

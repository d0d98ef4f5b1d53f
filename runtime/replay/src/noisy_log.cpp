#include "floorcast/replay/noisy_log.hpp"

#include <algorithm>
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

// One line of the text: all its bytes (with the line end, if any), its fields (`f`, positions
// in the line after a first line's byte-order mark, which starts `offset` bytes into `whole`)
// and its first field.
struct Line {
  std::size_t number = 0;  // 1-based
  std::string_view whole;
  std::size_t offset = 0;
  std::string_view type;
};

template <class Fn>
void for_each_line(std::string_view text, std::vector<Field>& f, Fn&& fn) {
  std::size_t pos = 0, number = 0;
  while (pos < text.size()) {
    const std::size_t eol = std::min(text.find('\n', pos), text.size());
    const std::size_t next = std::min(eol + 1, text.size());
    Line l;
    l.number = ++number;
    l.whole = text.substr(pos, next - pos);
    std::string_view line = text.substr(pos, eol - pos);
    if (l.number == 1 && line.starts_with(kBom)) {
      line.remove_prefix(kBom.size());
      l.offset = kBom.size();
    }
    split(line, f);
    l.type = f.empty() ? std::string_view() : line.substr(f[0].begin, f[0].size);
    fn(static_cast<const Line&>(l));
    pos = next;
  }
}

bool is_scan(std::string_view type) { return type == "FLASER" || type == "RLASER"; }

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
  // First what the rewrite refuses, before the log is parsed: a floorcast log (its header is
  // the first line that is not blank or a comment, as read_log_file detects it) would otherwise
  // fail on its first ODOM record's field count, which says nothing useful.
  std::vector<Field> f;
  std::size_t scan_lines = 0;
  bool format_known = false;
  for_each_line(text, f, [&](const Line& l) {
    if (l.type.empty() || l.type[0] == '#') return;
    if (!format_known && l.type == "floorcast-log")
      core::fail("noisy-log: ", name,
                 " is a floorcast log: noisy-log rewrites CARMEN logs (replay --odometry "
                 "reference reads floorcast logs as they are)");
    format_known = true;
    if (l.type == "ROBOTLASER1")
      core::fail(name, ":", l.number,
                 ": ROBOTLASER1: its one robot pose is the scan's reference and its odometry both, "
                 "so a noisy copy would lose the reference; noisy-log rewrites FLASER and RLASER "
                 "lines only");
    if (is_scan(l.type)) ++scan_lines;
  });
  std::istringstream in{std::string(text)};
  const logs::Log log = logs::read_carmen(in, name);
  if (log.scans.empty())
    core::fail("noisy-log: ", name, " has no scans (FLASER or RLASER lines) to rewrite");
  // read_carmen makes one scan of each FLASER / RLASER line, in file order: scan k is the k-th.
  if (scan_lines != log.scans.size())
    core::fail("noisy-log: ", name, ": ", scan_lines, " scan lines but ", log.scans.size(),
               " scans read (the reader and the rewriter disagree: please report)");

  NoisyLogResult res;
  res.input_mount = derive_mount(log);
  res.scans = log.scans.size();
  const std::vector<core::Pose2> odometry = noisy_odometry(log, noise, seed);
  res.text.reserve(text.size() + text.size() / 8);  // the odometry is printed longer
  std::size_t scan = 0;
  for_each_line(text, f, [&](const Line& l) {
    res.lines = l.number;
    if (!is_scan(l.type)) {
      res.text.append(l.whole);
      return;
    }
    // FLASER n r1..rn x y theta odom_x odom_y odom_theta ...: read_carmen has checked the
    // counts, so the odometry fields are 2 + n + 3 .. 2 + n + 5. The bytes between and around
    // them are copied as they are.
    const std::size_t first = 2 + log.scans[scan].ranges.size() + 3;
    const core::Pose2& p = odometry[scan++];
    const std::string value[3] = {exact_decimal(p.x), exact_decimal(p.y), exact_decimal(p.theta)};
    std::size_t kept = 0;  // bytes of l.whole copied so far
    for (std::size_t k = 0; k < 3; ++k) {
      const Field& field = f[first + k];
      const std::size_t begin = l.offset + field.begin;
      res.text.append(l.whole.substr(kept, begin - kept));
      res.text.append(value[k]);
      kept = begin + field.size;
    }
    res.text.append(l.whole.substr(kept));  // the rest, and the line end if there is one
  });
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

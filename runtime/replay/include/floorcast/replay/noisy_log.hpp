#pragma once
// A CARMEN log whose odometry is the synthetic noisy odometry of `floorcast replay --odometry
// reference` (`floorcast noisy-log`, issue 14 "against the peer"): a peer that reads its
// odometry from the log (MRPT's carmen2rawlog) then runs on exactly the odometry floorcast's
// noisy replays use.
//
// What is rewritten: the odom_x odom_y odom_theta fields of every FLASER and RLASER line, the
// pose both floorcast's CARMEN reader (logs::read_carmen: ScanRecord::odometry) and MRPT's
// (carmen_log_parse_line: its CObservationOdometry) take as the scan's odometry. Scan k gets the
// pose ReferenceOdometry(noise, seed) gives for scan k when the whole log is replayed from scan
// 0, so `replay --log OUT --odometry log` is `replay --log IN --odometry reference` with the same
// noise and seed (equal tracks; the numbers are written in their shortest form that parses back
// to the same double). Everything else is kept byte for byte: the other fields and the spacing
// between them, the laser pose x y theta (floorcast's reference), every other line, the line
// ends. ODOM lines keep the log's odometry: neither reader uses them when the scans carry an
// odometry pose, as every FLASER line does.
//
// Refused: a ROBOTLASER1 line (its one robot pose is floorcast's reference and odometry both:
// replacing it would lose the reference), a floorcast-format log (replay --odometry reference
// reads those directly), a log without scans.
#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <string>
#include <string_view>

#include "floorcast/logs/log.hpp"
#include "floorcast/mcl/config.hpp"
#include "floorcast/replay/from_data.hpp"
#include "floorcast/replay/replay.hpp"

namespace floorcast::replay {

struct NoisyLogOptions {
  mcl::MotionConfig noise = default_odometry_noise();  // replay's --odometry-noise
  std::uint64_t seed = 7;                              // replay's --odometry-seed default
  std::uint64_t max_text_bytes = logs::kDefaultMaxLogBytes;
};

struct NoisyLogResult {
  std::string text;          // the rewritten log
  std::size_t lines = 0;     // lines of the log
  std::size_t scans = 0;     // FLASER / RLASER lines whose odometry was replaced
  MountFromLog input_mount;  // the input's laser-to-robot offset, which the output no longer shows
};

// The rewritten text of the CARMEN log `text` (named `name` in messages). Throws naming the
// file and line for what it refuses (above) and for anything logs::read_carmen refuses.
NoisyLogResult noisy_carmen_log(std::string_view text, std::string_view name,
                                const mcl::MotionConfig& noise, std::uint64_t seed);

// Reads `in` (plain or gzip), rewrites it and writes `out` atomically (a temporary beside it,
// renamed on success). Refuses an `out` that is `in` (or a link to it) and an `out` named
// .gz (the output is plain text, as carmen2rawlog reads it); validates the noise as replay
// --odometry-noise. The returned text is the file's.
NoisyLogResult write_noisy_log(const std::filesystem::path& in, const std::filesystem::path& out,
                               const NoisyLogOptions& options);

}  // namespace floorcast::replay

#pragma once
// The Jukebox: the robot's CuePlayer (cues.hpp), as the reference robot's Jukebox (appendix X)
// played its WAV files. For a cue it plays SOUNDS_DIR/<to_string(cue)>.wav through `aplay -q`
// when that file exists, else speaks the cue's text through `espeak-ng`, else only logs it.
//
// Never blocks the loop: play() only queues the cue (a mutex, a string copy, a wake-up). The
// Jukebox's own thread starts the player as a child process with posix_spawn (stdin, stdout and
// stderr on /dev/null), reaps it with waitpid(WNOHANG) every 10 ms until it ends, and then starts
// the next cue. The spawn is on that thread, not in play(), because posix_spawn returns only
// once the child has exec'd: 6-7 ms of wall time measured on the loaded 2-core machine
// (docs/performance.md), a third of the cycle's 20 ms budget. The destructor waits a bounded
// time for the sound that plays, then kills it. Programs are looked up on PATH once, at
// construction.
//
// One sound at a time, the rest queued: a cue that comes while another plays waits in a bounded
// queue (the oldest dropped when it is full), so two cues close together (lift_enter, then
// lift_ride 3 s later) are both heard whole and in order, and a burst cannot build a backlog
// that would announce stale news minutes late. Replacing the playing sound would cut a word
// off mid-way.
//
// WAVs present in SOUNDS_DIR are validated at construction (RIFF/WAVE, a PCM fmt chunk, a data
// chunk within the file): a damaged file is refused then, not discovered in the field.
#include <sys/types.h>

#include <array>
#include <condition_variable>
#include <cstddef>
#include <cstdint>
#include <deque>
#include <filesystem>
#include <functional>
#include <mutex>
#include <optional>
#include <string>
#include <string_view>
#include <thread>

#include "floorcast/robot/cues.hpp"

namespace floorcast::robot {

// What a WAV file's header says (RIFF/WAVE, the canonical "fmt " + "data" layout; other
// chunks such as LIST are skipped).
struct WavInfo {
  int channels = 0;
  int sample_rate_hz = 0;
  int bits_per_sample = 0;
  std::uint32_t data_bytes = 0;
  double duration_s() const;
};
// Reads and checks the header; throws floorcast::core::Error naming the file, the byte offset
// and what was expected (not RIFF/WAVE, no fmt or data chunk, not PCM, a chunk past the end).
WavInfo read_wav_info(const std::filesystem::path& path);

// Every cue, in declaration order (for docs, tests and the sounds check).
inline constexpr std::array kAllCues{
    Cue::start,       Cue::progress_25, Cue::progress_50, Cue::progress_75, Cue::arrived,
    Cue::lift_wait,   Cue::lift_enter,  Cue::lift_ride,   Cue::lift_leave,  Cue::lost,
    Cue::relocalized, Cue::low_battery, Cue::blocked,     Cue::stopped};
// The words the robot says for a cue when the loop has nothing more specific.
const char* default_text(Cue cue);

struct JukeboxOptions {
  std::filesystem::path sounds_dir;  // SOUNDS_DIR ("" or missing: speech only)
  bool quiet = false;                // log only, spawn nothing (`floorcast run --quiet`)
  std::size_t max_queued = 3;        // cues waiting behind the one playing
  // Searched for aplay and espeak-ng; unset: the PATH environment variable.
  std::optional<std::string> search_path;
  // How long the destructor lets the sound that plays finish before killing it.
  double shutdown_wait_s = 1.0;
  // Where each cue is logged (one line, e.g. "cue lost: lost, relocalizing (aplay lost.wav)");
  // unset: standard error. Called from play()'s thread or the Jukebox's, never concurrently.
  std::function<void(std::string_view)> log;
};

class Jukebox final : public CuePlayer {
 public:
  explicit Jukebox(JukeboxOptions options);
  // Drops the queued cues, lets the one playing finish for shutdown_wait_s, then kills it.
  ~Jukebox() override;
  Jukebox(const Jukebox&) = delete;
  Jukebox& operator=(const Jukebox&) = delete;

  void play(Cue cue, const std::string& text) override;

  // What construction found.
  const std::filesystem::path& aplay() const { return aplay_; }  // "" if not on PATH
  const std::filesystem::path& espeak() const { return espeak_; }
  bool has_wav(Cue cue) const { return !wav_[std::size_t(cue)].empty(); }
  // State, for tests and the console.
  bool idle() const;            // nothing playing, nothing queued
  std::size_t queued() const;   // waiting behind the one playing
  std::size_t dropped() const;  // cues dropped from a full queue
  std::size_t spawned() const;  // players started
  pid_t child() const;          // the player running, or -1

 private:
  struct Pending {
    Cue cue;
    std::string text;
  };
  void run();                     // the Jukebox's thread
  pid_t spawn(const Pending& p);  // -1 when nothing was started
  void finish(pid_t pid);         // the destructor's bounded wait, then SIGKILL
  void log(const std::string& line);

  JukeboxOptions options_;
  std::filesystem::path aplay_, espeak_;
  std::array<std::filesystem::path, kAllCues.size()> wav_;
  mutable std::mutex mutex_;
  std::condition_variable wake_;
  std::deque<Pending> queue_;
  bool busy_ = false, stop_ = false;
  pid_t child_ = -1;
  std::size_t dropped_ = 0, spawned_ = 0;
  std::mutex log_mutex_;
  std::thread worker_;  // last: started once everything above is constructed
};

}  // namespace floorcast::robot

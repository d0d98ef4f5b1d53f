#include "floorcast/robot/jukebox.hpp"

#include <fcntl.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <thread>
#include <vector>

#include "floorcast/core/error.hpp"
#include "floorcast/core/file_io.hpp"

extern char** environ;

namespace floorcast::robot {
namespace {

std::uint32_t le32(const std::string& b, std::size_t i) {
  return std::uint32_t(std::uint8_t(b[i])) | std::uint32_t(std::uint8_t(b[i + 1])) << 8 |
         std::uint32_t(std::uint8_t(b[i + 2])) << 16 | std::uint32_t(std::uint8_t(b[i + 3])) << 24;
}
std::uint16_t le16(const std::string& b, std::size_t i) {
  return std::uint16_t(std::uint8_t(b[i]) | std::uint8_t(b[i + 1]) << 8);
}

std::filesystem::path find_on_path(const std::string& search_path, const char* program) {
  std::size_t begin = 0;
  while (begin <= search_path.size()) {
    const std::size_t end = std::min(search_path.find(':', begin), search_path.size());
    const std::string dir = search_path.substr(begin, end - begin);
    begin = end + 1;
    if (dir.empty()) continue;  // an empty entry means ".": never trust the working directory
    const std::filesystem::path candidate = std::filesystem::path(dir) / program;
    std::error_code ec;
    if (std::filesystem::is_regular_file(candidate, ec) && ::access(candidate.c_str(), X_OK) == 0)
      return candidate;
  }
  return {};
}

}  // namespace

double WavInfo::duration_s() const {
  const double bytes_per_s = double(sample_rate_hz) * channels * (bits_per_sample / 8);
  return bytes_per_s > 0 ? data_bytes / bytes_per_s : 0.0;
}

WavInfo read_wav_info(const std::filesystem::path& path) {
  // A cue is a few seconds of audio; 64 MiB is far beyond any of them.
  const std::string b = core::read_file(path, std::size_t{64} << 20);
  const std::string name = path.string();
  if (b.size() < 12 || b.compare(0, 4, "RIFF") != 0 || b.compare(8, 4, "WAVE") != 0)
    core::fail(name, ": byte 0: not a WAV file (expected 'RIFF' <size> 'WAVE')");
  const std::uint64_t riff_end = std::uint64_t(le32(b, 4)) + 8;
  if (riff_end > b.size())
    core::fail(name, ": byte 4: the RIFF size says ", riff_end, " bytes, the file has ", b.size(),
               " (truncated)");
  WavInfo info;
  bool have_fmt = false, have_data = false;
  int block_align = 0;
  for (std::uint64_t at = 12; at + 8 <= riff_end && !have_data;) {
    const std::string id = b.substr(std::size_t(at), 4);
    const std::uint64_t size = le32(b, std::size_t(at) + 4);
    const std::uint64_t body = at + 8;
    if (body + size > riff_end)
      core::fail(name, ": byte ", at, ": chunk '", id, "' of ", size,
                 " bytes runs past the end of the RIFF data (", riff_end, " bytes)");
    if (id == "fmt ") {
      if (size < 16) core::fail(name, ": byte ", at, ": fmt chunk of ", size, " bytes (< 16)");
      const auto i = std::size_t(body);
      const int format = le16(b, i);
      info.channels = le16(b, i + 2);
      info.sample_rate_hz = int(le32(b, i + 4));
      const std::uint32_t byte_rate = le32(b, i + 8);
      block_align = le16(b, i + 12);
      info.bits_per_sample = le16(b, i + 14);
      // 1 PCM, 0xFFFE WAVE_FORMAT_EXTENSIBLE (PCM in the sub-format for what we write).
      if (format != 1 && format != 0xFFFE)
        core::fail(name, ": byte ", i, ": audio format ", format, ", expected 1 (PCM)");
      if (info.channels < 1 || info.channels > 8)
        core::fail(name, ": byte ", i + 2, ": ", info.channels, " channels (expected 1..8)");
      if (info.sample_rate_hz < 8000 || info.sample_rate_hz > 192000)
        core::fail(name, ": byte ", i + 4, ": sample rate ", info.sample_rate_hz,
                   " Hz outside 8000..192000");
      if (info.bits_per_sample != 8 && info.bits_per_sample != 16 && info.bits_per_sample != 24 &&
          info.bits_per_sample != 32)
        core::fail(name, ": byte ", i + 14, ": ", info.bits_per_sample,
                   " bits per sample (expected 8, 16, 24 or 32)");
      if (block_align != info.channels * info.bits_per_sample / 8 ||
          byte_rate != std::uint32_t(info.sample_rate_hz) * std::uint32_t(block_align))
        core::fail(name, ": byte ", i + 8, ": byte rate ", byte_rate, " and block align ",
                   block_align, " disagree with ", info.channels, " channels x ",
                   info.bits_per_sample, " bits at ", info.sample_rate_hz, " Hz");
      have_fmt = true;
    } else if (id == "data") {
      if (!have_fmt) core::fail(name, ": byte ", at, ": data chunk before the fmt chunk");
      if (size == 0 || size % std::uint64_t(block_align) != 0)
        core::fail(name, ": byte ", at, ": data chunk of ", size,
                   " bytes (expected a positive multiple of ", block_align, ")");
      info.data_bytes = std::uint32_t(size);
      have_data = true;
    }
    at = body + size + (size & 1);  // chunks are padded to an even length
  }
  if (!have_fmt) core::fail(name, ": no fmt chunk");
  if (!have_data) core::fail(name, ": no data chunk");
  return info;
}

const char* default_text(Cue cue) {
  switch (cue) {
    case Cue::start:
      return "starting";
    case Cue::progress_25:
      return "25 percent";
    case Cue::progress_50:
      return "50 percent";
    case Cue::progress_75:
      return "75 percent";
    case Cue::arrived:
      return "arrived";
    case Cue::lift_wait:
      return "waiting for the lift";
    case Cue::lift_enter:
      return "entering the lift";
    case Cue::lift_ride:
      return "riding the lift";
    case Cue::lift_leave:
      return "leaving the lift";
    case Cue::lost:
      return "lost, relocalizing";
    case Cue::relocalized:
      return "found again, resuming";
    case Cue::low_battery:
      return "battery low";
    case Cue::blocked:
      return "the way is blocked, replanning";
    case Cue::stopped:
      return "stopped";
  }
  return "?";
}

Jukebox::Jukebox(JukeboxOptions options) : options_(std::move(options)) {
  if (!options_.log)
    options_.log = [](std::string_view line) {
      std::fprintf(stderr, "%.*s\n", int(line.size()), line.data());
    };
  if (options_.max_queued > 64)
    core::fail("jukebox: max_queued ", options_.max_queued, " (at most 64)");
  if (!(options_.shutdown_wait_s >= 0 && options_.shutdown_wait_s <= 60))
    core::fail("jukebox: shutdown_wait_s ", options_.shutdown_wait_s, " outside 0..60 s");
  const char* env_path = std::getenv("PATH");
  const std::string search = options_.search_path ? *options_.search_path
                             : env_path           ? env_path
                                                  : "";
  aplay_ = find_on_path(search, "aplay");
  espeak_ = find_on_path(search, "espeak-ng");
  if (!options_.sounds_dir.empty())
    for (const Cue c : kAllCues) {
      const auto file = options_.sounds_dir / (std::string(to_string(c)) + ".wav");
      std::error_code ec;
      if (!std::filesystem::exists(file, ec)) continue;
      read_wav_info(file);  // throws on a damaged file
      wav_[std::size_t(c)] = file;
    }
  if (!options_.quiet) worker_ = std::thread([this] { run(); });
}

Jukebox::~Jukebox() {
  {
    std::lock_guard lock(mutex_);
    stop_ = true;
    queue_.clear();
  }
  wake_.notify_all();
  if (worker_.joinable()) worker_.join();
}

bool Jukebox::idle() const {
  std::lock_guard lock(mutex_);
  return !busy_ && queue_.empty();
}
std::size_t Jukebox::queued() const {
  std::lock_guard lock(mutex_);
  return queue_.size();
}
std::size_t Jukebox::dropped() const {
  std::lock_guard lock(mutex_);
  return dropped_;
}
std::size_t Jukebox::spawned() const {
  std::lock_guard lock(mutex_);
  return spawned_;
}
pid_t Jukebox::child() const {
  std::lock_guard lock(mutex_);
  return child_;
}

void Jukebox::log(const std::string& line) {
  std::lock_guard lock(log_mutex_);
  options_.log(line);
}

void Jukebox::play(Cue cue, const std::string& text) {
  std::string words = text.empty() ? std::string(default_text(cue)) : text;
  if (options_.quiet) {
    log(std::string("cue ") + to_string(cue) + ": " + words + " (quiet)");
    return;
  }
  std::optional<Cue> dropped;
  {
    std::lock_guard lock(mutex_);
    const bool waits = busy_ || !queue_.empty();
    if (waits && options_.max_queued == 0) {
      dropped = cue;
    } else {
      if (waits && queue_.size() >= options_.max_queued) {
        dropped = queue_.front().cue;
        queue_.pop_front();
      }
      queue_.push_back({cue, std::move(words)});
    }
    if (dropped) ++dropped_;
  }
  wake_.notify_one();
  if (dropped) log(std::string("cue ") + to_string(*dropped) + ": dropped (cues waiting)");
}

void Jukebox::run() {
  std::unique_lock lock(mutex_);
  for (;;) {
    wake_.wait(lock, [&] { return stop_ || !queue_.empty(); });
    if (stop_) return;
    const Pending p = std::move(queue_.front());
    queue_.pop_front();
    busy_ = true;
    lock.unlock();
    const pid_t pid = spawn(p);
    lock.lock();
    if (pid > 0) {
      child_ = pid;
      ++spawned_;
      // Reaped without blocking, every 10 ms, until it ends or the Jukebox is destroyed.
      for (;;) {
        int status = 0;
        const pid_t r = ::waitpid(pid, &status, WNOHANG);
        if (r == pid || (r < 0 && errno != EINTR)) break;
        if (stop_) {
          lock.unlock();
          finish(pid);
          lock.lock();
          break;
        }
        wake_.wait_for(lock, std::chrono::milliseconds(10), [&] { return stop_; });
      }
      child_ = -1;
    }
    busy_ = false;
  }
}

void Jukebox::finish(pid_t pid) {
  using clock = std::chrono::steady_clock;
  const auto give_up = clock::now() + std::chrono::duration<double>(options_.shutdown_wait_s);
  int status = 0;
  while (clock::now() < give_up) {
    const pid_t r = ::waitpid(pid, &status, WNOHANG);
    if (r == pid || (r < 0 && errno != EINTR)) return;
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  ::kill(pid, SIGKILL);  // a player holds no state worth a graceful end
  while (::waitpid(pid, &status, 0) < 0 && errno == EINTR) {
  }
}

pid_t Jukebox::spawn(const Pending& p) {
  const auto& wav = wav_[std::size_t(p.cue)];
  std::vector<std::string> args;
  std::string how;
  if (!wav.empty() && !aplay_.empty()) {
    args = {aplay_.string(), "-q", wav.string()};
    how = "aplay " + wav.filename().string();
  } else if (!espeak_.empty()) {
    args = {espeak_.string(), p.text};
    how = "espeak-ng";
  }
  const std::string line = std::string("cue ") + to_string(p.cue) + ": " + p.text;
  if (args.empty()) {
    log(line + " (no player: neither aplay with a WAV nor espeak-ng)");
    return -1;
  }
  std::vector<char*> argv;
  for (auto& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);
  posix_spawn_file_actions_t fa;
  posix_spawn_file_actions_init(&fa);
  posix_spawn_file_actions_addopen(&fa, 0, "/dev/null", O_RDONLY, 0);
  posix_spawn_file_actions_addopen(&fa, 1, "/dev/null", O_WRONLY, 0);
  posix_spawn_file_actions_addopen(&fa, 2, "/dev/null", O_WRONLY, 0);
  pid_t pid = -1;
  const int err = ::posix_spawn(&pid, argv[0], &fa, nullptr, argv.data(), environ);
  posix_spawn_file_actions_destroy(&fa);
  if (err != 0) {
    // A sound that cannot be played is not a reason to stop the robot: say so and go on.
    log(line + " (" + how + " failed to start: " + std::strerror(err) + ")");
    return -1;
  }
  log(line + " (" + how + ")");
  return pid;
}

}  // namespace floorcast::robot

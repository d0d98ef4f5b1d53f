#include "floorcast/robot/jukebox.hpp"

#include <gtest/gtest.h>
#include <sys/stat.h>
#include <unistd.h>

#include <chrono>
#include <fstream>
#include <set>
#include <sstream>
#include <thread>

#include "floorcast/core/error.hpp"
#include "floorcast/testing/testing.hpp"

namespace floorcast::robot {
namespace {

namespace fs = std::filesystem;
using std::chrono::milliseconds;
using steady = std::chrono::steady_clock;

// A minimal valid WAV: mono 16-bit PCM at 8000 Hz, `samples` samples of silence.
std::string wav_bytes(std::uint32_t samples) {
  auto u32 = [](std::string& s, std::uint32_t v) {
    for (int i = 0; i < 4; ++i) s += char((v >> (8 * i)) & 0xFF);
  };
  auto u16 = [](std::string& s, std::uint16_t v) {
    s += char(v & 0xFF);
    s += char(v >> 8);
  };
  std::string s = "RIFF";
  u32(s, 36 + samples * 2);
  s += "WAVEfmt ";
  u32(s, 16);
  u16(s, 1);
  u16(s, 1);
  u32(s, 8000);
  u32(s, 16000);
  u16(s, 2);
  u16(s, 16);
  s += "data";
  u32(s, samples * 2);
  s.append(samples * 2, '\0');
  return s;
}

void write(const fs::path& p, const std::string& bytes) {
  std::ofstream(p, std::ios::binary) << bytes;
}

std::string slurp(const fs::path& p) {
  std::ifstream in(p);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

// Children of this process as /proc lists them, with their state letter ('Z' a zombie).
std::vector<std::pair<int, char>> children() {
  std::vector<std::pair<int, char>> out;
  for (const auto& e : fs::directory_iterator("/proc")) {
    const std::string name = e.path().filename().string();
    if (name.find_first_not_of("0123456789") != std::string::npos) continue;
    const std::string stat = slurp(e.path() / "stat");
    const auto close = stat.rfind(')');
    if (close == std::string::npos) continue;
    std::istringstream rest(stat.substr(close + 2));
    char state = '?';
    int ppid = 0;
    rest >> state >> ppid;
    if (ppid == int(::getpid())) out.emplace_back(std::stoi(name), state);
  }
  return out;
}

// A fake player on a private PATH: appends "<program>|arg|arg..." to calls.txt, then sleeps.
struct FakePlayers {
  testing::TempDir tmp;
  fs::path bin = tmp.path() / "bin", sounds = tmp.path() / "sounds",
           calls = tmp.path() / "calls.txt";
  explicit FakePlayers(double sleep_s = 0.4) {
    fs::create_directories(bin);
    fs::create_directories(sounds);
    for (const char* program : {"aplay", "espeak-ng"}) {
      const fs::path p = bin / program;
      std::ofstream(p) << "#!/bin/sh\n"
                       << "line=" << program << "\n"
                       << "for a in \"$@\"; do line=\"$line|$a\"; done\n"
                       << "echo \"$line\" >> '" << calls.string() << "'\n"
                       << "exec sleep " << sleep_s << "\n";
      ::chmod(p.c_str(), 0755);
    }
  }
  JukeboxOptions options() const {
    JukeboxOptions o;
    o.sounds_dir = sounds;
    o.search_path = "/nonexistent:" + bin.string();
    o.log = [](std::string_view) {};
    return o;
  }
  // The calls recorded so far, waiting up to `timeout` for at least `n`.
  std::vector<std::string> wait_calls(std::size_t n, milliseconds timeout = milliseconds(5000)) {
    const auto until = steady::now() + timeout;
    std::vector<std::string> lines;
    do {
      lines.clear();
      std::istringstream in(slurp(calls));
      for (std::string l; std::getline(in, l);) lines.push_back(l);
      if (lines.size() >= n) break;
      std::this_thread::sleep_for(milliseconds(10));
    } while (steady::now() < until);
    return lines;
  }
};

// Waits until `done()` holds (at most `timeout`); returns whether it does.
template <class F>
bool wait_until(F done, milliseconds timeout = milliseconds(10000)) {
  const auto until = steady::now() + timeout;
  while (!done() && steady::now() < until) std::this_thread::sleep_for(milliseconds(5));
  return done();
}
// Until nothing plays or waits.
bool drain(const Jukebox& j) {
  return wait_until([&] { return j.idle(); });
}

// kAllCues lists every Cue once, in declaration order (the Jukebox indexes its WAVs by it).
TEST(Jukebox, EveryCueIsListedWithItsOwnFileName) {
  std::set<std::string> files;
  for (std::size_t i = 0; i < kAllCues.size(); ++i) {
    EXPECT_EQ(std::size_t(kAllCues[i]), i);
    EXPECT_TRUE(files.insert(to_string(kAllCues[i])).second) << to_string(kAllCues[i]);
    EXPECT_STRNE(default_text(kAllCues[i]), "?");
  }
  EXPECT_EQ(std::size_t(Cue::stopped) + 1, kAllCues.size());  // the enum's last value
}

TEST(Jukebox, PlaysTheWavWithoutBlockingAndReapsThePlayer) {
  FakePlayers f(0.5);
  write(f.sounds / "lost.wav", wav_bytes(800));
  Jukebox j(f.options());
  EXPECT_EQ(j.aplay(), f.bin / "aplay");
  EXPECT_EQ(j.espeak(), f.bin / "espeak-ng");
  ASSERT_TRUE(j.has_wav(Cue::lost));
  EXPECT_FALSE(j.has_wav(Cue::start));

  const auto t0 = steady::now();
  j.play(Cue::lost, "lost, relocalizing");
  const auto took = steady::now() - t0;
  // play() only queues: it returns in microseconds (docs/performance.md); 50 ms leaves room for
  // a loaded machine and is still far below the player's 500 ms.
  EXPECT_LT(took, milliseconds(50)) << "play() waited for the player";
  EXPECT_TRUE(wait_until([&] { return j.spawned() == 1; }));
  EXPECT_FALSE(j.idle());
  EXPECT_GT(j.child(), 0);

  const auto calls = f.wait_calls(1);
  ASSERT_EQ(calls.size(), 1u);
  EXPECT_EQ(calls[0], "aplay|-q|" + (f.sounds / "lost.wav").string());

  const auto during = children();
  ASSERT_EQ(during.size(), 1u);
  EXPECT_EQ(during[0].first, int(j.child()));
  ASSERT_TRUE(drain(j));
  EXPECT_EQ(j.child(), -1);
  EXPECT_TRUE(children().empty()) << "a player was left as a child (zombie or running)";
}

TEST(Jukebox, AMissingWavFallsBackToSpeech) {
  FakePlayers f(0.05);
  Jukebox j(f.options());
  j.play(Cue::lift_ride, "riding the lift to floor 1");
  const auto calls = f.wait_calls(1);
  ASSERT_EQ(calls.size(), 1u);
  EXPECT_EQ(calls[0], "espeak-ng|riding the lift to floor 1");
  EXPECT_TRUE(drain(j));
  EXPECT_TRUE(children().empty());
}

TEST(Jukebox, AnEmptyTextSpeaksTheCuesOwnWords) {
  FakePlayers f(0.05);
  Jukebox j(f.options());
  j.play(Cue::low_battery, "");
  const auto calls = f.wait_calls(1);
  ASSERT_EQ(calls.size(), 1u);
  EXPECT_EQ(calls[0], std::string("espeak-ng|") + default_text(Cue::low_battery));
  EXPECT_TRUE(drain(j));
}

TEST(Jukebox, QuietModeSpawnsNothingAndLogs) {
  FakePlayers f(0.05);
  write(f.sounds / "lost.wav", wav_bytes(800));
  auto o = f.options();
  o.quiet = true;
  std::vector<std::string> log;
  o.log = [&](std::string_view l) { log.emplace_back(l); };
  Jukebox j(o);
  j.play(Cue::lost, "lost");
  j.play(Cue::start, "starting");
  EXPECT_EQ(j.spawned(), 0u);
  EXPECT_TRUE(j.idle());
  std::this_thread::sleep_for(milliseconds(200));
  EXPECT_FALSE(fs::exists(f.calls));
  EXPECT_TRUE(children().empty());
  ASSERT_EQ(log.size(), 2u);
  EXPECT_NE(log[0].find("cue lost: lost"), std::string::npos) << log[0];
}

TEST(Jukebox, CuesWhilePlayingQueueInOrderAndTheOldestIsDroppedWhenFull) {
  FakePlayers f(0.3);
  auto o = f.options();
  o.max_queued = 2;
  Jukebox j(o);
  j.play(Cue::start, "one");
  ASSERT_TRUE(wait_until([&] { return j.spawned() == 1; }));  // "one" plays for 300 ms
  j.play(Cue::progress_25, "two");
  j.play(Cue::progress_50, "three");
  j.play(Cue::progress_75, "four");  // queue full: "two" is dropped
  EXPECT_EQ(j.spawned(), 1u);
  EXPECT_EQ(j.queued(), 2u);
  EXPECT_EQ(j.dropped(), 1u);
  ASSERT_TRUE(drain(j));
  const auto calls = f.wait_calls(3);
  ASSERT_EQ(calls.size(), 3u);
  EXPECT_EQ(calls[0], "espeak-ng|one");
  EXPECT_EQ(calls[1], "espeak-ng|three");
  EXPECT_EQ(calls[2], "espeak-ng|four");
  EXPECT_EQ(j.spawned(), 3u);
  EXPECT_TRUE(children().empty());
}

TEST(Jukebox, TheDestructorKillsAPlayerThatOutlivesItsWait) {
  FakePlayers f(30.0);
  auto o = f.options();
  o.shutdown_wait_s = 0.1;
  const auto t0 = steady::now();
  {
    Jukebox j(o);
    j.play(Cue::start, "a long story");
    j.play(Cue::arrived, "queued, never played");
    f.wait_calls(1);
    EXPECT_EQ(children().size(), 1u);
  }
  EXPECT_LT(steady::now() - t0, milliseconds(3000));
  EXPECT_TRUE(children().empty());
  EXPECT_EQ(f.wait_calls(1, milliseconds(0)).size(), 1u);
}

TEST(Jukebox, WithoutAnyPlayerItOnlyLogs) {
  testing::TempDir tmp;
  JukeboxOptions o;
  o.search_path = tmp.path().string();
  std::vector<std::string> log;
  o.log = [&](std::string_view l) { log.emplace_back(l); };
  Jukebox j(o);
  EXPECT_TRUE(j.aplay().empty());
  EXPECT_TRUE(j.espeak().empty());
  j.play(Cue::blocked, "blocked");
  ASSERT_TRUE(drain(j));
  EXPECT_EQ(j.spawned(), 0u);
  ASSERT_EQ(log.size(), 1u);
  EXPECT_NE(log[0].find("no player"), std::string::npos) << log[0];
}

// The machine's own aplay and espeak-ng (Debian's; without a sound card both exit at once with
// an ALSA error): the player ends, is reaped, and the next cue plays.
TEST(Jukebox, TheMachinesPlayersEndAndAreReaped) {
  JukeboxOptions o;
  o.sounds_dir = FLOORCAST_SOUNDS_DIR;
  o.log = [](std::string_view) {};
  Jukebox j(o);
  if (j.aplay().empty() || j.espeak().empty()) GTEST_SKIP() << "aplay or espeak-ng not on PATH";
  j.play(Cue::progress_25, "25 percent");  // aplay progress-25.wav
  j.play(Cue::start, "starting");          // espeak-ng
  // The WAV is 0.35 s long; espeak-ng's phrase about a second: generous for a loaded machine.
  ASSERT_TRUE(wait_until([&] { return j.idle(); }, milliseconds(15000)));
  EXPECT_EQ(j.spawned(), 2u);
  EXPECT_TRUE(children().empty());
}

TEST(Jukebox, ADamagedWavIsRefusedAtConstruction) {
  FakePlayers f;
  std::string bad = wav_bytes(800);
  bad.resize(100);  // truncated: the RIFF size says more
  write(f.sounds / "progress-50.wav", bad);
  try {
    Jukebox j(f.options());
    FAIL() << "no error";
  } catch (const core::Error& e) {
    EXPECT_NE(std::string(e.what()).find("progress-50.wav: byte 4"), std::string::npos) << e.what();
  }
}

TEST(WavInfo, ReadsTheHeaderAndRefusesWhatIsNotAPcmWav) {
  testing::TempDir tmp;
  const fs::path p = tmp.path() / "x.wav";
  write(p, wav_bytes(4000));
  const WavInfo w = read_wav_info(p);
  EXPECT_EQ(w.channels, 1);
  EXPECT_EQ(w.sample_rate_hz, 8000);
  EXPECT_EQ(w.bits_per_sample, 16);
  EXPECT_EQ(w.data_bytes, 8000u);
  EXPECT_DOUBLE_EQ(w.duration_s(), 0.5);

  auto refused = [&](std::string bytes, const std::string& expected) {
    write(p, bytes);
    try {
      read_wav_info(p);
      ADD_FAILURE() << "accepted, expected: " << expected;
    } catch (const core::Error& e) {
      EXPECT_NE(std::string(e.what()).find(expected), std::string::npos) << e.what();
    }
  };
  std::string b = wav_bytes(10);
  b[0] = 'X';
  refused(b, "byte 0: not a WAV file");
  b = wav_bytes(10);
  b[20] = 3;  // IEEE float
  refused(b, "byte 20: audio format 3");
  b = wav_bytes(10);
  b[12] = 'j';  // the fmt chunk becomes 'jmt ': data comes first
  refused(b, "data chunk before the fmt chunk");
  b = wav_bytes(10);
  b[40] = 21;  // data size 21: not whole samples, and past the end
  refused(b, "byte 36: chunk 'data'");
}

// The cues the repository ships (data/sounds) are valid WAVs whose names are cues, so the
// bundle (make bundle copies data/sounds) can rely on them.
TEST(Sounds, EveryShippedWavIsAValidCue) {
  std::set<std::string> names;
  for (const Cue c : kAllCues) names.insert(std::string(to_string(c)) + ".wav");
  std::size_t n = 0;
  for (const auto& e : fs::directory_iterator(FLOORCAST_SOUNDS_DIR)) {
    SCOPED_TRACE(e.path().string());
    EXPECT_EQ(e.path().extension(), ".wav");
    EXPECT_TRUE(names.count(e.path().filename().string())) << "not the name of a cue";
    const WavInfo w = read_wav_info(e.path());
    EXPECT_EQ(w.channels, 1);
    EXPECT_EQ(w.bits_per_sample, 16);
    EXPECT_EQ(w.sample_rate_hz, 22050);
    EXPECT_GT(w.duration_s(), 0.1);
    EXPECT_LT(w.duration_s(), 5.0);
    ++n;
  }
  EXPECT_EQ(n, 5u);  // progress-25/50/75/100 and lost (docs/formats.md#cues)
  JukeboxOptions o;
  o.sounds_dir = FLOORCAST_SOUNDS_DIR;
  o.quiet = true;
  Jukebox j(o);
  for (const Cue c :
       {Cue::progress_25, Cue::progress_50, Cue::progress_75, Cue::arrived, Cue::lost})
    EXPECT_TRUE(j.has_wav(c)) << to_string(c);
}

}  // namespace
}  // namespace floorcast::robot

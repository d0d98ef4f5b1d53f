#include "floorcast/core/atomic_file.hpp"

#include <fcntl.h>
#include <signal.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <charconv>
#include <climits>
#include <cstring>
#include <random>

#include "floorcast/core/error.hpp"

namespace floorcast::core {
namespace fs = std::filesystem;

namespace {
std::string random_suffix() {
  static thread_local std::mt19937_64 rng{std::random_device{}()};
  static constexpr char kAlphabet[] = "abcdefghijklmnopqrstuvwxyz0123456789";
  std::string s(8, 'x');
  for (char& c : s) c = kAlphabet[rng() % (sizeof(kAlphabet) - 1)];
  return s;
}

// The registry of live temporaries, read by the signal handler: fixed storage, lock-free
// atomics, no allocation. A tool has a few outputs open at once (map-tools grid: 4).
constexpr int kSlots = 64;
struct Slot {
  std::atomic<int> state{0};  // 0 free, 1 being filled or emptied, 2 live
  char path[PATH_MAX] = {};
};
Slot g_slots[kSlots];
static_assert(std::atomic<int>::is_always_lock_free);

int register_temporary(const fs::path& p) {
  const std::string& s = p.native();
  if (s.size() >= PATH_MAX) return -1;  // too long to register: only the destructor removes it
  for (int i = 0; i < kSlots; ++i) {
    int expected = 0;
    if (!g_slots[i].state.compare_exchange_strong(expected, 1)) continue;
    std::memcpy(g_slots[i].path, s.c_str(), s.size() + 1);
    g_slots[i].state.store(2);
    return i;
  }
  return -1;
}

void unregister_temporary(int slot) {
  if (slot < 0) return;
  g_slots[slot].state.store(0);
}

extern "C" void remove_temporaries_and_reraise(int sig) {
  const int saved = errno;
  for (Slot& s : g_slots)
    if (s.state.load() == 2) ::unlink(s.path);
  errno = saved;
  // SA_RESETHAND restored the default action on entry; the signal, blocked in its handler,
  // is delivered again when the handler returns and ends the process as it would have.
  ::raise(sig);
}

// "<name>.tmp.<pid>." prefix check; returns the pid or -1.
long temp_pid(const std::string& file_name, const std::string& target_name) {
  const std::string prefix = target_name + ".tmp.";
  if (file_name.compare(0, prefix.size(), prefix) != 0) return -1;
  const char* b = file_name.data() + prefix.size();
  const char* e = file_name.data() + file_name.size();
  long pid = -1;
  const auto [p, ec] = std::from_chars(b, e, pid);
  if (ec != std::errc() || p == b || p == e || *p != '.' || pid <= 0) return -1;
  return pid;
}

void fsync_path(const fs::path& p) {
  const int fd = ::open(p.c_str(), O_RDONLY | O_CLOEXEC);
  if (fd < 0) return;  // best effort: the rename is what makes the write atomic
  ::fsync(fd);
  ::close(fd);
}
}  // namespace

AtomicFile::AtomicFile(fs::path target) : target_(std::move(target)) {
  const fs::path dir = target_.has_parent_path() ? target_.parent_path() : fs::path(".");
  std::error_code ec;
  if (!fs::is_directory(dir, ec))
    fail(target_.string(), ": cannot write: directory ", dir.string(), " does not exist");
  if (::access(dir.c_str(), W_OK) != 0)
    fail(target_.string(), ": cannot write: directory ", dir.string(), " is not writable (",
         std::strerror(errno), ")");
  if (fs::is_directory(target_, ec)) fail(target_.string(), ": cannot write: it is a directory");
  for (const fs::path& stale : stale_temporaries(target_)) fs::remove(stale, ec);
  temp_ = target_;
  temp_ += ".tmp." + std::to_string(::getpid()) + "." + random_suffix();
  slot_ = register_temporary(temp_);
}

AtomicFile::~AtomicFile() {
  if (!committed_) {
    std::error_code ec;
    fs::remove(temp_, ec);
  }
  unregister_temporary(slot_);
}

std::vector<fs::path> stale_temporaries(const fs::path& target) {
  std::vector<fs::path> out;
  const fs::path dir = target.has_parent_path() ? target.parent_path() : fs::path(".");
  const std::string name = target.filename().string();
  std::error_code ec;
  for (auto it = fs::directory_iterator(dir, ec); !ec && it != fs::directory_iterator();
       it.increment(ec)) {
    const long pid = temp_pid(it->path().filename().string(), name);
    if (pid <= 0 || pid == long(::getpid())) continue;
    if (::kill(pid_t(pid), 0) != 0 && errno == ESRCH) out.push_back(it->path());
  }
  return out;
}

void install_temporary_cleanup() {
  struct sigaction sa {};
  sa.sa_handler = remove_temporaries_and_reraise;
  sigemptyset(&sa.sa_mask);
  sa.sa_flags = SA_RESETHAND;
  for (int sig : {SIGINT, SIGTERM, SIGHUP}) ::sigaction(sig, &sa, nullptr);
}

void AtomicFile::commit() {
  if (!fs::exists(temp_)) fail(target_.string(), ": nothing was written to ", temp_.string());
  fsync_path(temp_);
  std::error_code ec;
  fs::rename(temp_, target_, ec);
  if (ec) fail(target_.string(), ": cannot rename ", temp_.string(), " over it: ", ec.message());
  committed_ = true;
  unregister_temporary(slot_);
  slot_ = -1;
}

void write_atomically(const fs::path& target, const std::function<void(const fs::path&)>& write) {
  AtomicFile file(target);
  write(file.temp_path());
  file.commit();
}

void write_file_atomically(const fs::path& target, std::string_view bytes) {
  write_atomically(target, [&](const fs::path& tmp) {
    const int fd = ::open(tmp.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
    if (fd < 0) fail(target.string(), ": cannot create ", tmp.string(), ": ", std::strerror(errno));
    std::size_t done = 0;
    while (done < bytes.size()) {
      const ssize_t n = ::write(fd, bytes.data() + done, bytes.size() - done);
      if (n < 0) {
        if (errno == EINTR) continue;
        const int err = errno;
        ::close(fd);
        fail(target.string(), ": write failed: ", std::strerror(err));
      }
      done += std::size_t(n);
    }
    if (::close(fd) != 0) fail(target.string(), ": close failed: ", std::strerror(errno));
  });
}

}  // namespace floorcast::core

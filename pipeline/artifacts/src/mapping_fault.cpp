#include "floorcast/artifacts/mapping_fault.hpp"

#include <signal.h>
#include <time.h>
#include <unistd.h>

#include <atomic>
#include <cstdint>
#include <cstring>
#include <mutex>

namespace floorcast::artifacts {
namespace {

// Fixed storage: the handler reads it without locks or allocation. A process maps a few tables
// (the current module's, the next one's, one being unmapped: robot::ModuleTables).
constexpr int kSlots = 32;
constexpr std::size_t kPathBytes = 256;

struct Slot {
  std::atomic<int> state{0};  // 0 free, 1 being filled or emptied, 2 live
  std::atomic<std::uintptr_t> begin{0}, end{0};
  char path[kPathBytes] = {};
};
Slot g_slots[kSlots];
std::atomic<MappingFaultHook> g_hook{nullptr};
static_assert(std::atomic<MappingFaultHook>::is_always_lock_free);
static_assert(std::atomic<std::uintptr_t>::is_always_lock_free);

void put(const char* s) {
  const std::size_t n = std::strlen(s);
  std::size_t done = 0;
  while (done < n) {
    const ssize_t w = ::write(STDERR_FILENO, s + done, n - done);
    if (w <= 0) return;
    done += std::size_t(w);
  }
}

extern "C" void on_sigbus(int sig, siginfo_t* info, void*) {
  const auto addr = reinterpret_cast<std::uintptr_t>(info->si_addr);
  for (Slot& s : g_slots) {
    if (s.state.load() != 2) continue;
    if (addr < s.begin.load() || addr >= s.end.load()) continue;
    put("floorcast: FATAL: the mapped ray table ");
    put(s.path);
    put(" was truncated or overwritten in place while in use (SIGBUS on reading it): "
        "stopping. Replace tables by rename (make bundle / deploy do), never by cp over them.\n");
    if (const MappingFaultHook hook = g_hook.load()) {
      hook();
      // The faulting thread cannot go on; the others get the time to act on the hook.
      const auto ns = std::chrono::nanoseconds(kFaultStopWait).count();
      timespec ts{time_t(ns / 1'000'000'000), long(ns % 1'000'000'000)};
      while (::nanosleep(&ts, &ts) != 0) {
      }
    }
    ::_exit(kMappingFaultExitCode);
  }
  // Not a table: the default action (the faulting instruction runs again and is killed).
  signal(sig, SIG_DFL);
}

void install_once() {
  static std::once_flag once;
  std::call_once(once, [] {
    struct sigaction sa {};
    sa.sa_sigaction = on_sigbus;
    sigemptyset(&sa.sa_mask);
    sa.sa_flags = SA_SIGINFO;
    sigaction(SIGBUS, &sa, nullptr);
  });
}

}  // namespace

void set_mapping_fault_hook(MappingFaultHook hook) { g_hook.store(hook); }

namespace fault_registry {

int register_mapping(const void* begin, std::size_t length, const char* path) {
  install_once();
  for (int i = 0; i < kSlots; ++i) {
    int expected = 0;
    if (!g_slots[i].state.compare_exchange_strong(expected, 1)) continue;
    Slot& s = g_slots[i];
    std::strncpy(s.path, path, kPathBytes - 1);
    s.path[kPathBytes - 1] = '\0';
    s.begin.store(reinterpret_cast<std::uintptr_t>(begin));
    s.end.store(reinterpret_cast<std::uintptr_t>(begin) + length);
    s.state.store(2);
    return i;
  }
  return -1;
}

void unregister_mapping(int slot) {
  if (slot < 0 || slot >= kSlots) return;
  g_slots[slot].state.store(1);
  g_slots[slot].begin.store(0);
  g_slots[slot].end.store(0);
  g_slots[slot].state.store(0);
}

}  // namespace fault_registry
}  // namespace floorcast::artifacts

#pragma once
// What happens when a mapped table changes under its mapping (issue 16). Tables are replaced by
// rename (make bundle, deploy, raycast-gen's AtomicFile): a mapping keeps the old inode and goes
// on reading it. A table overwritten in place (`cp new.h5 rays.h5` truncates, then writes) is
// another matter: pages beyond the new end raise SIGBUS on the next read, and pages inside it
// change silently.
//
// floorcast detects both without a cost per lookup:
// - each block of a table is verified on its first touch (RayTable: CRC-32C and the file's
//   size, fstat on the open descriptor), so a rewritten block or a shrunken file is an Error
//   before a range of it is used;
// - a process-wide SIGBUS handler, installed with the first mapping, catches the read of a page
//   that vanished after its block was verified. A thread cannot continue past that read, so the
//   handler writes one line naming the table, calls the hook (the runtime requests its stop
//   there: the drivers' I/O threads stop the motors), waits kFaultStopWait for them, and exits
//   with status kMappingFaultExitCode. A SIGBUS outside every table is left to the default
//   action.
#include <chrono>
#include <cstddef>

namespace floorcast::artifacts {

inline constexpr int kMappingFaultExitCode = 74;  // EX_IOERR (sysexits.h)
inline constexpr std::chrono::milliseconds kFaultStopWait{500};

// Runs in the signal handler: it must be async-signal-safe (e.g. store to a lock-free atomic).
using MappingFaultHook = void (*)();
void set_mapping_fault_hook(MappingFaultHook hook);

namespace fault_registry {
// The mapped byte range of a table, by path (copied; truncated to 255 bytes in the message).
// Returns a slot for unregister_mapping, or -1 when all slots are taken (the table is then only
// protected by its block checks).
int register_mapping(const void* begin, std::size_t length, const char* path);
void unregister_mapping(int slot);
}  // namespace fault_registry

}  // namespace floorcast::artifacts

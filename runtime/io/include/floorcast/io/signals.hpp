#pragma once
// SIGINT and SIGTERM as a stop request, the one way every floorcast process ends on a signal
// (the runtime, lidar-bridge, the simulators). The handler only sets a lock-free atomic flag
// (async-signal-safe); the device drivers' I/O threads and the mains' loops poll it. It is
// installed without SA_RESTART, so a blocking call in a main (a read of stdin) returns EINTR
// instead of holding the process.
#include <atomic>

namespace floorcast::io {

void install_stop_signals();
bool stop_requested();
// Sets the flag as a signal would (async-signal-safe): e.g. from the SIGBUS handler of a table
// that changed under its mapping (artifacts/mapping_fault.hpp), so the drivers stop the motors.
void request_stop();
// The flag itself, for loops that take a std::atomic<bool> to stop on.
const std::atomic<bool>& stop_flag();

}  // namespace floorcast::io

#pragma once
// Counting every operator new of a test binary, for the tests that prove a hot path allocates
// nothing (the filter's update, the robot loop's cycle, the LIDAR driver and receiver). Link
// floorcast::counting_new: it replaces the global operator new and delete of the whole binary,
// so it belongs to a test executable of its own.
namespace floorcast::testing {

// operator new calls (all forms) since the program started.
long allocation_count();

}  // namespace floorcast::testing

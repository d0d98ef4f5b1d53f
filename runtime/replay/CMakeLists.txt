# floorcast::replay: a log through the robot loop (log-backed ScanSource / BaseSource / Clock
# over floorcast::robot) and sensor calibration, over a mapped table.
add_library(floorcast_replay STATIC src/replay.cpp src/log_sources.cpp src/replay_picture.cpp
  src/from_data.cpp src/noisy_log.cpp)
add_library(floorcast::replay ALIAS floorcast_replay)
target_include_directories(floorcast_replay PUBLIC include)
target_link_libraries(floorcast_replay
  PUBLIC floorcast::robot floorcast::io floorcast::mcl floorcast::logs floorcast::artifacts
         floorcast::picture)
floorcast_warnings(floorcast_replay)

# Test-only helpers other components' tests use too (the floorcast CLI test, the from-log
# end-to-end test): a small room and a drive through it as a log, a table written to rays.h5.
add_library(floorcast_replay_testing INTERFACE)
add_library(floorcast::replay_testing ALIAS floorcast_replay_testing)
target_include_directories(floorcast_replay_testing INTERFACE testing/include)
target_link_libraries(floorcast_replay_testing
  INTERFACE floorcast::logs floorcast::artifacts floorcast::mcl_testing)

find_package(ZLIB REQUIRED)  # noisy_log_test writes a .gz log
floorcast_test(replay_test SOURCES src/replay_test.cpp src/log_sources_test.cpp src/intel_test.cpp
  src/replay_picture_test.cpp
  src/from_data_test.cpp src/noisy_log_test.cpp
  LIBS floorcast::replay floorcast::replay_testing floorcast::mcl_testing ZLIB::ZLIB)

# Its own binary: it replaces the global operator new to count allocations.
floorcast_test(replay_allocation_test SOURCES src/loop_allocation_test.cpp
  LIBS floorcast::counting_new floorcast::replay floorcast::replay_testing floorcast::io_testing)

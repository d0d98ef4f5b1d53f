# floorcast::robot: the robot's main loop over the seams (io's Clock, ScanSource, BaseSource,
# DriveSink; Localizer, EstimateSink), and MclLocalizer, the Localizer over the particle filter.
# The loop itself sees only the seams; `floorcast replay` feeds it log-backed sources.
# Mission is `floorcast run`'s loop (route, modules, lifts, lost, cues, status, state file).
add_library(floorcast_robot STATIC src/loop.cpp src/mcl_localizer.cpp src/module_tables.cpp
  src/mission.cpp src/scan_agreement.cpp src/scan_motion.cpp src/state_file.cpp src/run_csv.cpp)
add_library(floorcast::robot ALIAS floorcast_robot)
target_include_directories(floorcast_robot PUBLIC include)
target_link_libraries(floorcast_robot PUBLIC floorcast::io floorcast::mcl floorcast::nav
  floorcast::logs floorcast::manifest Eigen3::Eigen)
floorcast_warnings(floorcast_robot)

floorcast_test(robot_test SOURCES src/loop_test.cpp src/mcl_localizer_test.cpp src/status_test.cpp
          src/scan_agreement_test.cpp src/scan_motion_test.cpp
          src/module_tables_test.cpp
  LIBS floorcast::robot floorcast::io_testing floorcast::mcl_testing)

# The cues helper's part of issue 12: the Jukebox (CuePlayer over aplay / espeak-ng) and the
# telemetry CSV writer (TelemetrySink).
target_sources(floorcast_robot PRIVATE src/jukebox.cpp src/telemetry_csv.cpp)
floorcast_test(robot_cues_test SOURCES src/jukebox_test.cpp src/telemetry_csv_test.cpp
  LIBS floorcast::robot)
target_compile_definitions(robot_cues_test PRIVATE
  FLOORCAST_SOUNDS_DIR="${PROJECT_SOURCE_DIR}/data/sounds")
floorcast_test(telemetry_csv_alloc_test SOURCES src/telemetry_csv_alloc_test.cpp
  LIBS floorcast::robot floorcast::counting_new)
floorcast_benchmark(cues_bench SOURCES src/cues_bench.cpp LIBS floorcast::robot)

# The run loop on fakes: a world that integrates the commands exactly and casts scans from a
# synthetic map (GridDdaCaster), tables written to a temporary floors directory.
floorcast_test(mission_test SOURCES src/mission_test.cpp src/state_file_test.cpp
  LIBS floorcast::robot floorcast::io_testing floorcast::mcl_testing floorcast::nav_testing
       floorcast::replay floorcast::replay_testing floorcast::testing)
target_compile_definitions(mission_test PRIVATE FLOORCAST_DOCS_DIR="${PROJECT_SOURCE_DIR}/docs")
# Its own binary: counting operator new replaces the global allocator.
floorcast_test(mission_allocation_test SOURCES src/mission_allocation_test.cpp
  LIBS floorcast::robot floorcast::io_testing floorcast::mcl_testing floorcast::nav_testing
       floorcast::replay_testing floorcast::testing floorcast::counting_new)

floorcast_benchmark(module_switch_bench SOURCES src/module_switch_bench.cpp
  LIBS floorcast::robot floorcast::mcl_testing floorcast::replay_testing floorcast::testing)
if(TARGET module_switch_bench)
  target_compile_definitions(module_switch_bench PRIVATE
    FLOORCAST_FLOORS_DIR="${CMAKE_BINARY_DIR}/floors")
endif()

# Compact against dense tables under the filter and at a module switch (issue 13).
floorcast_benchmark(compact_table_bench SOURCES src/compact_table_bench.cpp LIBS floorcast::robot)

# The place search that seeds a global localization, on campus module 01 (docs/performance.md).
floorcast_benchmark(place_search_bench SOURCES src/place_search_bench.cpp LIBS floorcast::robot)
if(TARGET place_search_bench)
  target_compile_definitions(place_search_bench PRIVATE
    FLOORCAST_FLOORS_DIR="${CMAKE_BINARY_DIR}/floors")
endif()

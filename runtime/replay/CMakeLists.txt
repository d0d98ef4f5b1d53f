# floorcast::replay: log replay through the filter and sensor calibration, over a mapped table.
add_library(floorcast_replay STATIC src/replay.cpp)
add_library(floorcast::replay ALIAS floorcast_replay)
target_include_directories(floorcast_replay PUBLIC include)
target_link_libraries(floorcast_replay PUBLIC floorcast::mcl floorcast::logs floorcast::artifacts)
floorcast_warnings(floorcast_replay)

floorcast_test(replay_test SOURCES src/replay_test.cpp src/intel_test.cpp
  LIBS floorcast::replay floorcast::mcl_testing)

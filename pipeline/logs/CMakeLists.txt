# floorcast::logs: CARMEN and floorcast log readers, the floorcast log writers (whole log and
# streaming), track.csv and its evaluation, and the renderer behind `map-tools from-log`. Below
# both sides: the toolchain (map-tools from-log) and the runtime (replay, recording) link it.
# It uses the artifacts' cell codes; zlib reads .gz logs (PRIVATE).
find_package(ZLIB REQUIRED)
add_library(floorcast_logs STATIC src/log.cpp src/track.cpp src/render.cpp)
add_library(floorcast::logs ALIAS floorcast_logs)
target_include_directories(floorcast_logs PUBLIC include)
target_link_libraries(floorcast_logs PUBLIC floorcast::core floorcast::artifacts PRIVATE ZLIB::ZLIB)
floorcast_warnings(floorcast_logs)

floorcast_test(logs_test SOURCES src/log_test.cpp src/track_test.cpp src/render_test.cpp
  LIBS floorcast::logs ZLIB::ZLIB)

floorcast_fuzzer(carmen_log_fuzz SOURCES fuzz/carmen_log_fuzz.cpp LIBS floorcast::logs
  CORPUS ${CMAKE_CURRENT_SOURCE_DIR}/fuzz/corpus/carmen)
floorcast_fuzzer(floorcast_log_fuzz SOURCES fuzz/floorcast_log_fuzz.cpp LIBS floorcast::logs
  CORPUS ${CMAKE_CURRENT_SOURCE_DIR}/fuzz/corpus/floorcast)

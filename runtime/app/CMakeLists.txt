# The `floorcast` command: replay, eval, calibrate-sensor. A thin main over floorcast::replay.
add_executable(floorcast main.cpp)
target_link_libraries(floorcast PRIVATE floorcast::replay floorcast::bundle CLI11::CLI11)
target_sources(floorcast PRIVATE roomba_command.cpp)
target_link_libraries(floorcast PRIVATE floorcast::roomba)
floorcast_warnings(floorcast)

floorcast_test(floorcast_cli_test SOURCES floorcast_cli_test.cpp
  LIBS floorcast::replay floorcast::mcl_testing)
target_compile_definitions(floorcast_cli_test PRIVATE FLOORCAST_EXE="$<TARGET_FILE:floorcast>")
add_dependencies(floorcast_cli_test floorcast)
# `map-tools from-log` end to end, when map-tools is built with it.
if(TARGET map-tools AND EXISTS ${PROJECT_SOURCE_DIR}/map-tools/src/from_log_command.cpp)
  target_compile_definitions(floorcast_cli_test PRIVATE MAPTOOLS_EXE="$<TARGET_FILE:map-tools>")
  add_dependencies(floorcast_cli_test map-tools)
endif()

# `floorcast roomba` against the simulated Roomba on a pty, the process run as a user runs it.
floorcast_test(roomba_command_test SOURCES roomba_command_test.cpp LIBS floorcast::sim_roomba)
target_compile_definitions(roomba_command_test PRIVATE FLOORCAST_EXE="$<TARGET_FILE:floorcast>")
add_dependencies(roomba_command_test floorcast)

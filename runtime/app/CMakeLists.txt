# The `floorcast` command: replay, eval, calibrate-sensor. A thin main over floorcast::replay.
add_executable(floorcast main.cpp
  lidar_command.cpp
)
target_link_libraries(floorcast PRIVATE floorcast::replay floorcast::bundle CLI11::CLI11)
target_link_libraries(floorcast PRIVATE floorcast::lidar floorcast::picture)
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

# `floorcast lidar` and lidar-bridge end to end against the RPLIDAR simulator on a pty.
floorcast_test(lidar_command_test SOURCES lidar_command_test.cpp
  LIBS floorcast::sim_rplidar floorcast::lidar floorcast::testing)
target_compile_definitions(lidar_command_test PRIVATE FLOORCAST_EXE="$<TARGET_FILE:floorcast>"
  LIDAR_BRIDGE_EXE="$<TARGET_FILE:lidar-bridge>")
add_dependencies(lidar_command_test floorcast lidar-bridge)

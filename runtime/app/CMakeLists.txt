# The `floorcast` command: replay, eval, calibrate-sensor. A thin main over floorcast::replay.
add_executable(floorcast main.cpp plan_command.cpp)
target_link_libraries(floorcast PRIVATE floorcast::replay floorcast::bundle floorcast::nav
  floorcast::picture CLI11::CLI11)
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

floorcast_test(plan_command_test SOURCES plan_command_test.cpp LIBS floorcast::nav_testing)
target_compile_definitions(plan_command_test PRIVATE FLOORCAST_EXE="$<TARGET_FILE:floorcast>"
  FLOORCAST_FLOORS_DIR="${CMAKE_BINARY_DIR}/floors"
  FLOORCAST_BUILDING="${PROJECT_SOURCE_DIR}/data/building.yaml")
add_dependencies(plan_command_test floorcast)

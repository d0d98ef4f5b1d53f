# Project-wide checks that belong to no single component.
add_test(NAME lean.runtime_links_no_toolchain_library
  COMMAND ${CMAKE_COMMAND} -DBINARY=$<TARGET_FILE:floorcast> -P ${CMAKE_CURRENT_SOURCE_DIR}/lean/check_lean.cmake)

# `map-tools from-log` end to end on a log written by floorcast::logs.
floorcast_test(from_log_test SOURCES from_log/from_log_test.cpp
  LIBS floorcast::logs floorcast::artifacts floorcast::replay_testing)
target_compile_definitions(from_log_test PRIVATE MAPTOOLS_EXE="$<TARGET_FILE:map-tools>")
add_dependencies(from_log_test map-tools)

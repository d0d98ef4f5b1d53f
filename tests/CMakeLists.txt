# Project-wide checks that belong to no single component.
add_test(NAME lean.runtime_links_no_toolchain_library
  COMMAND ${CMAKE_COMMAND} -DBINARY=$<TARGET_FILE:floorcast> -P ${CMAKE_CURRENT_SOURCE_DIR}/lean/check_lean.cmake)

# `map-tools from-log` end to end on a log written by floorcast::logs.
floorcast_test(from_log_test SOURCES from_log/from_log_test.cpp
  LIBS floorcast::logs floorcast::artifacts floorcast::replay_testing)
target_compile_definitions(from_log_test PRIVATE MAPTOOLS_EXE="$<TARGET_FILE:map-tools>")
add_dependencies(from_log_test map-tools)

# The robot end to end (tests/robot/e2e.sh): floorcast-sim and floorcast run on the lift fixture
# (tests/robot/fixture), every check on the simulator's truth. The fixture's floors are built once
# by robot.fixture_floors with the real map-tools and raycast-gen.
set(_robot_floors ${CMAKE_BINARY_DIR}/tests/robot/floors)
add_test(NAME robot.fixture_floors
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/robot/e2e.sh ${PROJECT_SOURCE_DIR}
          $<TARGET_FILE:floorcast> $<TARGET_FILE:floorcast-sim> ${_robot_floors} build
          $<TARGET_FILE:map-tools> $<TARGET_FILE:raycast-gen> $<TARGET_FILE:floors-tool>)
set_tests_properties(robot.fixture_floors PROPERTIES FIXTURES_SETUP robot_floors TIMEOUT 300)
foreach(scenario module door lift kidnap lidar-silent port-drop sigterm)
  add_test(NAME robot.e2e.${scenario}
    COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/robot/e2e.sh ${PROJECT_SOURCE_DIR}
            $<TARGET_FILE:floorcast> $<TARGET_FILE:floorcast-sim> ${_robot_floors} ${scenario})
  set_tests_properties(robot.e2e.${scenario} PROPERTIES FIXTURES_REQUIRED robot_floors
    TIMEOUT 400 RUN_SERIAL TRUE)
endforeach()
add_subdirectory(package)

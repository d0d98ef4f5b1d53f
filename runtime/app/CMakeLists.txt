# The `floorcast` command: floorcast::app (run_cli and one file per subcommand) and a thin main.
# A subcommand is <name>_command.cpp with add_<name>_command(CLI::App&) (commands.hpp).
add_library(floorcast_app STATIC
  cli.cpp config_options.cpp
  replay_command.cpp noisy_log_command.cpp eval_command.cpp calibrate_sensor_command.cpp verify_bundle_command.cpp
  roomba_command.cpp lidar_command.cpp ports_command.cpp plan_command.cpp
  telemetry_command.cpp score_command.cpp run_command.cpp follow_sim_command.cpp
  robot_yaml.cpp service_command.cpp udev_rules.cpp)
add_library(floorcast::app ALIAS floorcast_app)
target_include_directories(floorcast_app PUBLIC include)
target_link_libraries(floorcast_app
  PUBLIC CLI11::CLI11
  PRIVATE floorcast::replay floorcast::bundle floorcast::logs floorcast::mcl floorcast::core
          floorcast::roomba floorcast::lidar floorcast::nav floorcast::picture
          floorcast::report floorcast::manifest floorcast::artifacts floorcast::robot floorcast::console)
floorcast_warnings(floorcast_app)

add_executable(floorcast main.cpp)
target_link_libraries(floorcast PRIVATE floorcast::app)
floorcast_warnings(floorcast)

find_package(ZLIB REQUIRED)  # the CLI test writes .gz logs
floorcast_test(floorcast_cli_test SOURCES floorcast_cli_test.cpp
  LIBS floorcast::replay_testing floorcast::logs floorcast::mcl floorcast::artifacts ZLIB::ZLIB)
target_compile_definitions(floorcast_cli_test PRIVATE FLOORCAST_EXE="$<TARGET_FILE:floorcast>")
add_dependencies(floorcast_cli_test floorcast)

# `floorcast roomba` against the simulated Roomba on a pty, the process run as a user runs it.
floorcast_test(roomba_command_test SOURCES roomba_command_test.cpp LIBS floorcast::sim_roomba)
target_compile_definitions(roomba_command_test PRIVATE FLOORCAST_EXE="$<TARGET_FILE:floorcast>")
add_dependencies(roomba_command_test floorcast)

# `floorcast lidar` and lidar-bridge end to end against the RPLIDAR simulator on a pty.
floorcast_test(lidar_command_test SOURCES lidar_command_test.cpp
  LIBS floorcast::sim_rplidar floorcast::lidar floorcast::testing)
target_compile_definitions(lidar_command_test PRIVATE FLOORCAST_EXE="$<TARGET_FILE:floorcast>"
  LIDAR_BRIDGE_EXE="$<TARGET_FILE:lidar-bridge>")
add_dependencies(lidar_command_test floorcast lidar-bridge)

# `floorcast plan` end to end on the campus (skips without build/floors).
floorcast_test(plan_command_test SOURCES plan_command_test.cpp LIBS floorcast::nav_testing)
target_compile_definitions(plan_command_test PRIVATE FLOORCAST_EXE="$<TARGET_FILE:floorcast>"
  FLOORCAST_FLOORS_DIR="${CMAKE_BINARY_DIR}/floors"
  FLOORCAST_BUILDING="${PROJECT_SOURCE_DIR}/data/building.yaml")
add_dependencies(plan_command_test floorcast)

# `floorcast ports` against both simulators on ptys, and a port that does not exist.
floorcast_test(ports_command_test SOURCES ports_command_test.cpp
  LIBS floorcast::sim_roomba floorcast::sim_rplidar floorcast::testing)
target_compile_definitions(ports_command_test PRIVATE FLOORCAST_EXE="$<TARGET_FILE:floorcast>")
add_dependencies(ports_command_test floorcast)

# `floorcast telemetry` and `floorcast score` on files written in the test (issue 12).
floorcast_test(report_commands_test SOURCES report_commands_test.cpp LIBS floorcast::artifacts)
target_compile_definitions(report_commands_test PRIVATE FLOORCAST_EXE="$<TARGET_FILE:floorcast>"
  FLOORCAST_FIXTURE_BUILDING="${PROJECT_SOURCE_DIR}/tests/pipeline/fixture/building.yaml")
add_dependencies(report_commands_test floorcast)

# `floorcast run` as a process on the simulated Roomba and UDP scans of a synthetic room.
floorcast_test(run_command_test REAL_TIME SOURCES run_command_test.cpp
  LIBS floorcast::sim_roomba floorcast::lidar floorcast::robot floorcast::mcl_testing
       floorcast::nav_testing floorcast::replay_testing floorcast::testing)
target_compile_definitions(run_command_test PRIVATE FLOORCAST_EXE="$<TARGET_FILE:floorcast>")
add_dependencies(run_command_test floorcast)

# `floorcast follow-sim` on a synthetic module, and on the campus (that one skips without build/floors).
floorcast_test(follow_sim_command_test SOURCES follow_sim_command_test.cpp
  LIBS floorcast::nav_testing floorcast::artifacts floorcast::testing)
target_compile_definitions(follow_sim_command_test PRIVATE FLOORCAST_EXE="$<TARGET_FILE:floorcast>"
  FLOORCAST_FLOORS_DIR="${CMAKE_BINARY_DIR}/floors"
  FLOORCAST_BUILDING="${PROJECT_SOURCE_DIR}/data/building.yaml")
add_dependencies(follow_sim_command_test floorcast)

# /etc/floorcast/robot.yaml and the udev rules the package ships (packaging/), issue 17.
floorcast_test(app_packaging_test SOURCES robot_yaml_test.cpp udev_rules_test.cpp
  LIBS floorcast::app floorcast::core floorcast::testing)
target_compile_definitions(app_packaging_test PRIVATE
  FLOORCAST_ROBOT_YAML="${PROJECT_SOURCE_DIR}/packaging/etc/robot.yaml"
  FLOORCAST_UDEV_RULES="${PROJECT_SOURCE_DIR}/packaging/udev/60-floorcast.rules")
target_include_directories(app_packaging_test PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})

# `floorcast service` as floorcast.service runs it (robot.yaml -> floorcast run).
floorcast_test(service_command_test SOURCES service_command_test.cpp LIBS floorcast::testing)
target_compile_definitions(service_command_test PRIVATE FLOORCAST_EXE="$<TARGET_FILE:floorcast>")
add_dependencies(service_command_test floorcast)

# floorcast::report: a run's CSV files read back for people (`floorcast telemetry`,
# `floorcast score`): validated CSV reading, cycle statistics and plots, scoring against the
# simulator's truth (docs/formats.md "Telemetry CSV", "Scores").
add_library(floorcast_report STATIC src/csv.cpp src/telemetry.cpp src/score.cpp src/plot_axes.cpp)
add_library(floorcast::report ALIAS floorcast_report)
target_include_directories(floorcast_report PUBLIC include)
target_link_libraries(floorcast_report PUBLIC floorcast::core floorcast::artifacts
  floorcast::picture)
floorcast_warnings(floorcast_report)

# The round trip with the robot's writer (TelemetryCsv) keeps the two ends of the format equal.
floorcast_test(report_test SOURCES src/csv_test.cpp src/telemetry_test.cpp src/score_test.cpp
  LIBS floorcast::report floorcast::robot)

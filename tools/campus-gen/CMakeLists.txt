# The deterministic campus generator (docs/campus.md). A tool for people who extend the campus;
# the pipeline never runs it.
add_library(campus_gen STATIC src/shapes.cpp src/layouts.cpp src/exports.cpp src/architect.cpp
  src/dxf_export.cpp)
target_include_directories(campus_gen PUBLIC src)
target_link_libraries(campus_gen PUBLIC floorcast::core floorcast::opencv)
floorcast_warnings(campus_gen)

add_executable(campus-gen src/main.cpp)
target_link_libraries(campus-gen PRIVATE campus_gen CLI11::CLI11)
floorcast_warnings(campus-gen)

floorcast_test(campus_gen_test SOURCES src/shapes_test.cpp src/exports_test.cpp LIBS campus_gen)

# The committed campus and fixture are what the generator writes today (regenerate and commit
# them when the generator changes: docs/campus.md).
add_test(NAME campus_gen.committed_data_is_current
  COMMAND bash -c "set -e; t=$(mktemp -d); trap 'rm -rf $t' EXIT; \
    '$<TARGET_FILE:campus-gen>' --out $t/data --sounds $t/data/sounds > /dev/null; \
    '$<TARGET_FILE:campus-gen>' --layout tiny --out $t/fixture > /dev/null; \
    '$<TARGET_FILE:campus-gen>' --layout lift --out $t/lift > /dev/null; \
    diff -r '${PROJECT_SOURCE_DIR}/data' $t/data; \
    diff -r '${PROJECT_SOURCE_DIR}/tests/pipeline/fixture' $t/fixture; \
    diff -r '${PROJECT_SOURCE_DIR}/tests/robot/fixture' $t/lift")

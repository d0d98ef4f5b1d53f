include(GoogleTest)

# floorcast_test(NAME SOURCES a_test.cpp ... LIBS lib ...)
# A GoogleTest executable beside the code it tests; each TEST becomes a ctest entry.
function(floorcast_test name)
  cmake_parse_arguments(ARG "" "" "SOURCES;LIBS" ${ARGN})
  add_executable(${name} ${ARG_SOURCES})
  floorcast_warnings(${name})
  target_link_libraries(${name} PRIVATE ${ARG_LIBS} floorcast::testing GTest::gtest_main GTest::gmock)
  gtest_discover_tests(${name}
    WORKING_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR}
    PROPERTIES ENVIRONMENT "FLOORCAST_DATASETS=${FLOORCAST_DATASETS_DIR}"
    DISCOVERY_TIMEOUT 60)
endfunction()

# floorcast_benchmark(NAME SOURCES ... LIBS ...): a Google Benchmark target, built by default,
# run by `make bench` (never by `make test`).
function(floorcast_benchmark name)
  if(NOT FLOORCAST_BENCHMARKS)
    return()
  endif()
  cmake_parse_arguments(ARG "" "" "SOURCES;LIBS" ${ARGN})
  add_executable(${name} ${ARG_SOURCES})
  floorcast_warnings(${name})
  target_link_libraries(${name} PRIVATE ${ARG_LIBS} benchmark::benchmark)
  # `make bench` runs every executable in build/bench/.
  set_target_properties(${name} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bench)
endfunction()

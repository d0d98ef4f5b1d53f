include(GoogleTest)

# floorcast_test(NAME SOURCES a_test.cpp ... LIBS lib ...)
# A GoogleTest executable beside the code it tests; each TEST becomes a ctest entry.
# REAL_TIME: the tests measure real-time deadlines (a driver and a simulator on a pty, 100 ms
# stop budgets): run them one at a time, never beside another test, so that on a 2-core
# machine a neighbour's build-heavy test cannot starve their threads past a deadline.
function(floorcast_test name)
  cmake_parse_arguments(ARG "REAL_TIME" "" "SOURCES;LIBS" ${ARGN})
  add_executable(${name} ${ARG_SOURCES})
  floorcast_warnings(${name})
  target_link_libraries(${name} PRIVATE ${ARG_LIBS} floorcast::testing GTest::gtest_main GTest::gmock)
  set(_serial FALSE)
  if(ARG_REAL_TIME)
    set(_serial TRUE)
  endif()
  gtest_discover_tests(${name}
    WORKING_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR}
    PROPERTIES ENVIRONMENT "FLOORCAST_DATASETS=${FLOORCAST_DATASETS_DIR}" RUN_SERIAL ${_serial}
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

# floorcast_fuzzer(NAME SOURCES fuzz.cpp ... LIBS lib ... [INCLUDES dir ...] CORPUS dir)
# A libFuzzer target: the sources define LLVMFuzzerTestOneInput(data, size). Always built as
# NAME_regression, a plain executable that feeds every file of CORPUS (the committed seeds and
# every crash once found) through the target: a ctest entry of `make test`. With
# -DFLOORCAST_FUZZ=ON (clang; `make fuzz`) it is also built as the real fuzzer NAME with
# -fsanitize=fuzzer,address,undefined, in $(BUILD)/fuzz/, which `make fuzz` runs for a bounded time.
# Both see cmake/fuzz/fuzz_files.hpp (scratch files for readers that take a path). Inputs that
# crash a reader whose fix is still pending stay in a sibling folder (fuzz/pending/), which is
# not under CORPUS and so not replayed.
set(FLOORCAST_FUZZ_DRIVER ${CMAKE_CURRENT_LIST_DIR}/fuzz/regression_main.cpp)
function(floorcast_fuzzer name)
  cmake_parse_arguments(ARG "" "CORPUS" "SOURCES;LIBS;INCLUDES" ${ARGN})
  if(NOT ARG_CORPUS OR NOT IS_DIRECTORY ${ARG_CORPUS})
    message(FATAL_ERROR "floorcast_fuzzer(${name}): CORPUS '${ARG_CORPUS}' is not a directory")
  endif()
  if(FLOORCAST_FUZZ)
    add_executable(${name} ${ARG_SOURCES})
    target_link_libraries(${name} PRIVATE ${ARG_LIBS})
    target_include_directories(${name} PRIVATE ${CMAKE_SOURCE_DIR}/cmake/fuzz ${ARG_INCLUDES})
    target_compile_options(${name} PRIVATE -fsanitize=fuzzer,address,undefined)
    target_link_options(${name} PRIVATE -fsanitize=fuzzer,address,undefined)
    set_target_properties(${name} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/fuzz)
    set_property(GLOBAL APPEND PROPERTY FLOORCAST_FUZZERS "${name}=${ARG_CORPUS}")
    if(NOT TARGET fuzzers)
      add_custom_target(fuzzers)
    endif()
    add_dependencies(fuzzers ${name})
  endif()
  add_executable(${name}_regression ${ARG_SOURCES} ${FLOORCAST_FUZZ_DRIVER})
  floorcast_warnings(${name}_regression)
  target_link_libraries(${name}_regression PRIVATE ${ARG_LIBS})
  target_include_directories(${name}_regression PRIVATE ${CMAKE_SOURCE_DIR}/cmake/fuzz ${ARG_INCLUDES})
  add_test(NAME fuzz_regression.${name} COMMAND ${name}_regression ${ARG_CORPUS})
endfunction()

# The list `make fuzz` reads: one line "name=corpus" per fuzzer.
function(floorcast_write_fuzzer_list)
  get_property(list GLOBAL PROPERTY FLOORCAST_FUZZERS)
  string(REPLACE ";" "\n" text "${list}")
  file(WRITE ${CMAKE_BINARY_DIR}/fuzz/fuzzers.txt "${text}\n")
endfunction()

# floorcast: offline map toolchain + lean localization runtime.
# One CMake library per component; the linker enforces the layering (docs/architecture in README).
cmake_minimum_required(VERSION 3.25)
project(floorcast VERSION 0.1.0 LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(FLOORCAST_SANITIZE "Build with AddressSanitizer + UndefinedBehaviorSanitizer" OFF)
option(FLOORCAST_BENCHMARKS "Build Google Benchmark targets" ON)
option(FLOORCAST_FUZZ "Also build the libFuzzer targets (clang; make fuzz)" OFF)

list(APPEND CMAKE_MODULE_PATH ${CMAKE_CURRENT_SOURCE_DIR}/cmake)
include(Dependencies)
include(Warnings)
include(Testing)

if(FLOORCAST_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()
if(FLOORCAST_FUZZ)
  # The fuzz build (clang, make fuzz) instruments every library the targets link, not just the
  # targets' own files: libFuzzer's coverage feedback and ASan's bounds checks must reach the
  # readers under test. UBSan stops at the first report, so libFuzzer saves it as a crash.
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-omit-frame-pointer
                      -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()

# Where the real test material lives (never copied into the repository). Tests that use it
# skip with a message when it is absent. Overridable at test time with FLOORCAST_DATASETS.
set(FLOORCAST_DATASETS_DIR "${CMAKE_CURRENT_SOURCE_DIR}/../shared/datasets" CACHE PATH "shared datasets")

enable_testing()

# Every component is listed: a missing folder is a configure error, never silently dropped code.
# Each consumer declares what it links in its own CMakeLists.txt.
add_subdirectory(pipeline)
add_subdirectory(map-tools)
add_subdirectory(raycast-gen)
add_subdirectory(runtime)
add_subdirectory(sim)
add_subdirectory(tools)
add_subdirectory(tests)
# Last: its install() rules name the targets above (the Debian packages, make package).
add_subdirectory(packaging)
floorcast_write_fuzzer_list()

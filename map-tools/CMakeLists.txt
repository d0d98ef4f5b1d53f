# map-tools: a library (tests link it; the command line is floorcast::maptools::run_cli, one file
# per subcommand) and a main that only forwards. OpenCV, CGAL, CLI11 and the log reader are
# PRIVATE; CGAL lives in exactly two translation units (src/cgal_*.cpp) because it compiles slowly.
# DXF drawings are read with dxflib (Debian libdxflib-dev; docs/map-preparation.md#dxf-drawings),
# private to map-tools: the runtime never sees it.
find_package(PkgConfig REQUIRED)
pkg_check_modules(dxflib REQUIRED IMPORTED_TARGET dxflib)
# build_plan_grid runs one step per file (src/plan_grid/, listed in plan_grid.hpp).
set(MAPTOOLS_PLAN_GRID_STEPS
  src/plan_grid/decode.cpp src/plan_grid/threshold.cpp src/plan_grid/specks.cpp src/plan_grid/doors.cpp
  src/plan_grid/crop.cpp src/plan_grid/boundary.cpp src/plan_grid/gaps.cpp
  src/plan_grid/flood.cpp src/plan_grid/openings.cpp src/plan_grid/leak.cpp
  src/plan_grid/grow.cpp src/plan_grid/resample.cpp src/plan_grid/preview.cpp)
add_library(floorcast_maptools STATIC
  src/plan_grid.cpp ${MAPTOOLS_PLAN_GRID_STEPS} src/polyline_csv.cpp src/rings.cpp
  src/navmesh_build.cpp src/jobs.cpp src/cgal_polygons.cpp src/cgal_triangulate.cpp
  src/cli.cpp src/grid_command.cpp src/polygons_command.cpp src/fit_command.cpp
  src/info_command.cpp src/from_log_command.cpp src/huge_pages.cpp
  src/ink.cpp src/layers_job.cpp src/layers_command.cpp
  src/dxf_read.cpp src/dxf_plan.cpp src/dxf_jobs.cpp src/dxf_layers.cpp src/dxf_command.cpp)
add_library(floorcast::maptools ALIAS floorcast_maptools)
target_include_directories(floorcast_maptools PUBLIC include)
target_link_libraries(floorcast_maptools
  PUBLIC floorcast::core floorcast::artifacts floorcast::manifest
  PRIVATE floorcast::rosmap floorcast::logs floorcast::opencv floorcast::picture CGAL::CGAL
          CLI11::CLI11 PkgConfig::dxflib)
floorcast_warnings(floorcast_maptools)
if(FLOORCAST_SANITIZE)
  # CGAL's arrangement iterators downcast list nodes in a way UBSan's vptr check reports
  # (Arrangement_2_iterators.h); the rest of UBSan and ASan stay on for these files.
  set_source_files_properties(src/cgal_polygons.cpp src/cgal_triangulate.cpp
                              PROPERTIES COMPILE_OPTIONS "-fno-sanitize=vptr")
endif()

add_executable(map-tools src/main.cpp)
target_link_libraries(map-tools PRIVATE floorcast::maptools)
floorcast_warnings(map-tools)

floorcast_test(maptools_test
  SOURCES src/plan_grid_test.cpp
          src/plan_grid/decode_test.cpp src/plan_grid/pooling_test.cpp
          src/plan_grid/specks_test.cpp src/plan_grid/doors_test.cpp src/plan_grid/crop_test.cpp src/plan_grid/boundary_test.cpp
          src/plan_grid/gaps_test.cpp src/plan_grid/flood_test.cpp src/plan_grid/openings_test.cpp
          src/plan_grid/leak_test.cpp src/plan_grid/grow_test.cpp src/plan_grid/resample_test.cpp
          src/plan_grid/preview_test.cpp
          src/polyline_csv_test.cpp src/rings_test.cpp src/navmesh_build_test.cpp
          src/jobs_test.cpp src/cli_test.cpp src/floorplans_test.cpp src/hostile_test.cpp
          src/dxf_test.cpp src/dxf_campus_test.cpp
  LIBS floorcast::maptools floorcast::rosmap floorcast::opencv yaml-cpp campus_gen)
target_include_directories(maptools_test PRIVATE src)
target_compile_definitions(maptools_test PRIVATE
  FLOORCAST_MAPTOOLS_TESTDATA="${CMAKE_CURRENT_SOURCE_DIR}/testdata"
  FLOORCAST_MAPTOOLS_EXE="$<TARGET_FILE:map-tools>")
add_dependencies(maptools_test map-tools)

# Coloured prints against the campus generator's architect's prints (tools/campus-gen).
floorcast_test(maptools_ink_test SOURCES src/ink_test.cpp
  LIBS floorcast::maptools floorcast::rosmap campus_gen floorcast::opencv)
target_include_directories(maptools_ink_test PRIVATE src)

floorcast_benchmark(maptools_bench SOURCES bench/maptools_bench.cpp
  LIBS floorcast::maptools floorcast::opencv)
floorcast_benchmark(dxf_bench SOURCES bench/dxf_bench.cpp LIBS floorcast::maptools)

# Fuzz targets of the two file readers here (fuzz/): the print's decode path and the polyline
# CSV with its ring fit. They compile the reader's own sources rather than link the whole
# library, whose CGAL translation units would dominate the clang fuzz build.
floorcast_fuzzer(image_decode_fuzz SOURCES fuzz/image_decode_fuzz.cpp src/plan_grid/decode.cpp
  LIBS floorcast::rosmap floorcast::artifacts floorcast::opencv
  INCLUDES ${CMAKE_CURRENT_SOURCE_DIR}/include ${CMAKE_CURRENT_SOURCE_DIR}/src
  CORPUS ${CMAKE_CURRENT_SOURCE_DIR}/fuzz/corpus/image)
floorcast_fuzzer(polyline_csv_fuzz SOURCES fuzz/polyline_csv_fuzz.cpp src/polyline_csv.cpp src/rings.cpp
  LIBS floorcast::artifacts floorcast::core
  INCLUDES ${CMAKE_CURRENT_SOURCE_DIR}/include
  CORPUS ${CMAKE_CURRENT_SOURCE_DIR}/fuzz/corpus/polyline_csv)
floorcast_fuzzer(dxf_read_fuzz SOURCES fuzz/dxf_read_fuzz.cpp src/dxf_read.cpp src/dxf_plan.cpp
  LIBS floorcast::artifacts floorcast::core PkgConfig::dxflib
  INCLUDES ${CMAKE_CURRENT_SOURCE_DIR}/include
  CORPUS ${CMAKE_CURRENT_SOURCE_DIR}/fuzz/corpus/dxf)

# map-tools: a library (tests link it) and a thin CLI11 main. OpenCV and CGAL are PRIVATE;
# CGAL lives in exactly two translation units (src/cgal_*.cpp) because it compiles slowly.
add_library(floorcast_maptools STATIC
  src/raster.cpp src/plan_grid.cpp src/polyline_csv.cpp src/rings.cpp src/navmesh_build.cpp
  src/jobs.cpp src/cgal_polygons.cpp src/cgal_triangulate.cpp)
add_library(floorcast::maptools ALIAS floorcast_maptools)
target_include_directories(floorcast_maptools PUBLIC include)
target_link_libraries(floorcast_maptools
  PUBLIC floorcast::core floorcast::artifacts floorcast::manifest
  PRIVATE floorcast::rosmap floorcast::opencv CGAL::CGAL)
floorcast_warnings(floorcast_maptools)
if(FLOORCAST_SANITIZE)
  # CGAL's arrangement iterators downcast list nodes in a way UBSan's vptr check reports
  # (Arrangement_2_iterators.h); the rest of UBSan and ASan stay on for these files.
  set_source_files_properties(src/cgal_polygons.cpp src/cgal_triangulate.cpp
                              PROPERTIES COMPILE_OPTIONS "-fno-sanitize=vptr")
endif()

set(MAPTOOLS_CLI_SOURCES src/main.cpp src/grid_command.cpp src/polygons_command.cpp
    src/info_command.cpp)
add_executable(map-tools ${MAPTOOLS_CLI_SOURCES})
# `map-tools from-log` (the MCL engineer's subcommand) joins when its file exists.
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/src/from_log_command.cpp)
  target_sources(map-tools PRIVATE src/from_log_command.cpp)
  target_compile_definitions(map-tools PRIVATE FLOORCAST_HAVE_FROM_LOG)
endif()
target_link_libraries(map-tools PRIVATE floorcast::maptools floorcast::artifacts CLI11::CLI11)
floorcast_warnings(map-tools)

floorcast_test(maptools_test
  SOURCES src/plan_grid_test.cpp src/polyline_csv_test.cpp src/rings_test.cpp
          src/navmesh_build_test.cpp src/jobs_test.cpp src/floorplans_test.cpp
  LIBS floorcast::maptools floorcast::rosmap floorcast::opencv yaml-cpp)
target_include_directories(maptools_test PRIVATE src)
target_compile_definitions(maptools_test PRIVATE
  FLOORCAST_MAPTOOLS_TESTDATA="${CMAKE_CURRENT_SOURCE_DIR}/testdata"
  FLOORCAST_MAPTOOLS_EXE="$<TARGET_FILE:map-tools>")
add_dependencies(maptools_test map-tools)

floorcast_benchmark(maptools_bench SOURCES bench/maptools_bench.cpp
  LIBS floorcast::maptools floorcast::opencv)

# All third-party dependencies come from Debian 12 packages (scripts/deps.sh installs them).
# Each is found once here; components link only what they need, heavy ones PRIVATE.
find_package(Threads REQUIRED)
find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(CLI11 REQUIRED)
find_package(yaml-cpp REQUIRED)
find_package(TBB REQUIRED)
find_package(GTest REQUIRED)
if(FLOORCAST_BENCHMARKS)
  find_package(benchmark REQUIRED)
endif()

# HDF5 C API only (no C++ bindings: the C API is stable and what the mmap reader needs).
find_package(HDF5 REQUIRED COMPONENTS C)
if(NOT TARGET floorcast::hdf5)
  add_library(floorcast::hdf5 INTERFACE IMPORTED)
  target_include_directories(floorcast::hdf5 SYSTEM INTERFACE ${HDF5_C_INCLUDE_DIRS} ${HDF5_INCLUDE_DIRS})
  target_link_libraries(floorcast::hdf5 INTERFACE ${HDF5_C_LIBRARIES} ${HDF5_LIBRARIES})
  target_compile_definitions(floorcast::hdf5 INTERFACE ${HDF5_C_DEFINITIONS} ${HDF5_DEFINITIONS})
endif()

# libzstd (the compact ray table's tiles, docs/formats.md#raysh5): Debian's libzstd-dev ships a
# pkg-config file, no CMake config.
find_package(PkgConfig REQUIRED)
pkg_check_modules(ZSTD REQUIRED IMPORTED_TARGET libzstd)

# Debian's per-module OpenCV -dev packages (core, imgproc, imgcodecs) ship no CMake config;
# only the libopencv-dev metapackage (which pulls in all of OpenCV) does. Find the three we use.
find_path(OpenCV_INCLUDE_DIR opencv2/core.hpp PATH_SUFFIXES opencv4 REQUIRED)
foreach(module core imgproc imgcodecs)
  find_library(OpenCV_${module}_LIBRARY opencv_${module} REQUIRED)
  add_library(floorcast::opencv_${module} SHARED IMPORTED)
  set_target_properties(floorcast::opencv_${module} PROPERTIES
    IMPORTED_LOCATION ${OpenCV_${module}_LIBRARY}
    INTERFACE_INCLUDE_DIRECTORIES ${OpenCV_INCLUDE_DIR})
endforeach()
add_library(floorcast::opencv INTERFACE IMPORTED)
target_link_libraries(floorcast::opencv INTERFACE
  floorcast::opencv_imgcodecs floorcast::opencv_imgproc floorcast::opencv_core)

# CGAL (header-only in 5.x) with GMP/MPFR for exact predicates.
find_package(CGAL REQUIRED)
# Embree 3 (the ray table generator only).
find_package(embree 3 REQUIRED)

# Fails if the runtime binary links any library of the offline toolchain (DESIGN.md: "The runtime
# is lean ... nothing of OpenCV, CGAL or Embree"). Run as: cmake -DBINARY=... -P check_lean.cmake
execute_process(COMMAND ldd ${BINARY} OUTPUT_VARIABLE libs RESULT_VARIABLE rc)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "ldd ${BINARY} failed")
endif()
# CGAL is header-only: its footprint in a binary is MPFR (GMP also comes with GnuTLS via HDF5).
foreach(heavy opencv embree mpfr tbb)
  string(TOLOWER "${libs}" lower)
  string(TOLOWER "${heavy}" h)
  if(lower MATCHES "lib${h}")
    message(FATAL_ERROR "${BINARY} links ${heavy}:\n${libs}")
  endif()
endforeach()
message(STATUS "${BINARY} links none of OpenCV, CGAL (MPFR), Embree, TBB")

# Project-wide checks that belong to no single component.
add_test(NAME lean.runtime_links_no_toolchain_library
  COMMAND ${CMAKE_COMMAND} -DBINARY=$<TARGET_FILE:floorcast> -P ${CMAKE_CURRENT_SOURCE_DIR}/lean/check_lean.cmake)

# floorcast::console: the map console in the browser (docs/console.md), an HTTP server over the
# run loop's StatusBoard. cpp-httplib is Debian's shared library (its header carries no
# implementation there); it is PRIVATE to this library. It adds libcpp-httplib.so.0.11 and
# libbrotlienc.so.1 to `floorcast`; ssl, crypto, zlib and brotli's package come with HDF5's curl.
find_package(PkgConfig REQUIRED)
pkg_check_modules(httplib REQUIRED IMPORTED_TARGET cpp-httplib)
find_package(ZLIB REQUIRED)  # the tests decode the maps' PNGs

# The page's files become a C++ source at build time: nothing is installed beside the binary.
set(_web_files index.html console.js console.css)
list(TRANSFORM _web_files PREPEND ${CMAKE_CURRENT_SOURCE_DIR}/web/ OUTPUT_VARIABLE _web_paths)
string(REPLACE ";" "," _web_list "${_web_files}")  # one argument on the command line
add_custom_command(
  OUTPUT ${CMAKE_CURRENT_BINARY_DIR}/web_assets.cpp
  COMMAND ${CMAKE_COMMAND} -DOUT=${CMAKE_CURRENT_BINARY_DIR}/web_assets.cpp
          -DFILES=${_web_list} -DROOT=${CMAKE_CURRENT_SOURCE_DIR}/web
          -P ${CMAKE_CURRENT_SOURCE_DIR}/cmake/embed.cmake
  DEPENDS ${_web_paths} ${CMAKE_CURRENT_SOURCE_DIR}/cmake/embed.cmake
  COMMENT "Embedding the console page")

add_library(floorcast_console STATIC src/json.cpp src/site.cpp src/api.cpp src/server.cpp
  ${CMAKE_CURRENT_BINARY_DIR}/web_assets.cpp)
add_library(floorcast::console ALIAS floorcast_console)
target_include_directories(floorcast_console PUBLIC include PRIVATE src)
target_link_libraries(floorcast_console
  PUBLIC floorcast::robot floorcast::manifest floorcast::artifacts floorcast::core
  PRIVATE floorcast::picture PkgConfig::httplib Threads::Threads)
floorcast_warnings(floorcast_console)

floorcast_test(console_test
  SOURCES src/json_test.cpp src/api_test.cpp src/site_test.cpp src/server_test.cpp
          testing/fixture.cpp
  LIBS floorcast::console floorcast::artifacts PkgConfig::httplib ZLIB::ZLIB)
target_include_directories(console_test PRIVATE testing src)
# The campus (`make floors`); Site.LoadsTheCampus skips when it is absent.
target_compile_definitions(console_test PRIVATE FLOORCAST_FLOORS_DIR="${CMAKE_BINARY_DIR}/floors"
  FLOORCAST_BUILDING="${PROJECT_SOURCE_DIR}/data/building.yaml"
  CONSOLE_WEB_DIR="${CMAKE_CURRENT_SOURCE_DIR}/web")

# The browser test: a Server over a scripted fake robot, driven by headless Chromium through
# the DevTools protocol (tests/browser_test.py; skips without chromium-headless-shell).
add_executable(console-demo-server testing/demo_server.cpp testing/fake_robot.cpp
  testing/fixture.cpp)
target_include_directories(console-demo-server PRIVATE testing)
target_link_libraries(console-demo-server PRIVATE floorcast::console floorcast::artifacts)
floorcast_warnings(console-demo-server)
find_package(Python3 REQUIRED COMPONENTS Interpreter)
add_test(NAME console.browser
  COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/tests/browser_test.py
          --server $<TARGET_FILE:console-demo-server>
          --out ${CMAKE_CURRENT_BINARY_DIR}/browser_test)
set_tests_properties(console.browser PROPERTIES TIMEOUT 120 SKIP_RETURN_CODE 77)

floorcast_benchmark(console_bench SOURCES src/console_bench.cpp LIBS floorcast::console)

floorcast_fuzzer(console_request_fuzz SOURCES fuzz/request_fuzz.cpp LIBS floorcast::console
  CORPUS ${CMAKE_CURRENT_SOURCE_DIR}/fuzz/corpus)

# Bundle integrity (docs/deployment.md): what `floorcast verify-bundle` and `replay --bundle` check.
add_library(floorcast_bundle STATIC src/bundle.cpp)
add_library(floorcast::bundle ALIAS floorcast_bundle)
target_include_directories(floorcast_bundle PUBLIC include)
target_link_libraries(floorcast_bundle PUBLIC floorcast::core PRIVATE floorcast::artifacts)
floorcast_warnings(floorcast_bundle)

floorcast_test(bundle_test SOURCES src/bundle_test.cpp LIBS floorcast::bundle floorcast::artifacts)

floorcast_fuzzer(bundle_manifest_fuzz SOURCES fuzz/manifest_fuzz.cpp LIBS floorcast::bundle
  CORPUS ${CMAKE_CURRENT_SOURCE_DIR}/fuzz/corpus)

# floorcast::picture: an RGB canvas, a few drawing primitives and a PNG encoder over zlib, for
# the plots of the lean runtime (scans, routes, trajectories), which links no OpenCV.
find_package(ZLIB REQUIRED)
add_library(floorcast_picture STATIC src/picture.cpp src/text.cpp)
add_library(floorcast::picture ALIAS floorcast_picture)
target_include_directories(floorcast_picture PUBLIC include)
target_link_libraries(floorcast_picture PUBLIC floorcast::core PRIVATE ZLIB::ZLIB)
floorcast_warnings(floorcast_picture)

floorcast_test(picture_test SOURCES src/picture_test.cpp src/text_test.cpp LIBS floorcast::picture ZLIB::ZLIB)

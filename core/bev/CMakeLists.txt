# png.cpp writes the PNG over zlib itself (indexed colour, which OpenCV cannot write).
find_package(ZLIB REQUIRED)
add_library(graft_bev canvas.cpp labels.cpp png.cpp landmarks.cpp relative_direction.cpp route.cpp json.cpp request_json.cpp)
target_link_libraries(graft_bev PUBLIC graft_scene PRIVATE opencv_core opencv_imgproc ZLIB::ZLIB)
target_include_directories(graft_bev PRIVATE ${OpenCV_INCLUDE_DIRS})

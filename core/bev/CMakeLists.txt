# png.cpp writes the PNG itself (indexed colour, which OpenCV cannot write); zlib for
# its CRCs and for images with too many colours for a palette.
add_library(graft_bev canvas.cpp labels.cpp png.cpp run_deflate.cpp landmarks.cpp relative_direction.cpp route.cpp)
target_link_libraries(graft_bev PUBLIC graft_scene PRIVATE opencv_core opencv_imgproc ZLIB::ZLIB)
target_include_directories(graft_bev PRIVATE ${OpenCV_INCLUDE_DIRS})

add_library(graft_bev canvas.cpp landmarks.cpp relative_direction.cpp route.cpp json.cpp request_json.cpp)
target_link_libraries(graft_bev PUBLIC graft_scene PRIVATE opencv_core opencv_imgproc opencv_imgcodecs)
target_include_directories(graft_bev PRIVATE ${OpenCV_INCLUDE_DIRS})

# graft-bev-sheet: a contact sheet of BEV views rendered locally from scene files (no server).
add_executable(graft-bev-sheet main.cpp sheet.cpp)
target_include_directories(graft-bev-sheet PRIVATE ${OpenCV_INCLUDE_DIRS})
target_link_libraries(graft-bev-sheet PRIVATE graft_wire opencv_core opencv_imgproc opencv_imgcodecs)

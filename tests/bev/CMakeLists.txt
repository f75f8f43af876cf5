add_executable(bev_test relative_direction_test.cpp route_test.cpp labels_test.cpp vsibench_direction_test.cpp png_test.cpp
               run_deflate_test.cpp)
target_link_libraries(bev_test PRIVATE graft_bev graft_wire ZLIB::ZLIB opencv_core opencv_imgproc opencv_imgcodecs GTest::gtest_main)
# png_test, run_deflate_test and labels_test include internal headers (core/bev/detail).
target_include_directories(bev_test PRIVATE ${OpenCV_INCLUDE_DIRS} ${PROJECT_SOURCE_DIR}/core)
target_compile_definitions(bev_test PRIVATE GRAFT_SHARED_DIR="${GRAFT_SHARED_DIR}" GRAFT_SAMPLE_DIR="${GRAFT_SAMPLE_DIR}")
gtest_discover_tests(bev_test)

add_executable(metrics_test metrics_test.cpp)
target_link_libraries(metrics_test PRIVATE graft_metrics GTest::gtest_main)
gtest_discover_tests(metrics_test)

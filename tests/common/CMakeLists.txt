add_executable(common_tests json_input_test.cpp implicit_sharing_test.cpp)
target_link_libraries(common_tests PRIVATE graft_common GTest::gtest_main Threads::Threads)
gtest_discover_tests(common_tests)

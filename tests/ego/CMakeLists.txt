add_executable(ego_tests score_test.cpp retrieval_test.cpp)
target_link_libraries(ego_tests PRIVATE graft_ego GTest::gtest_main)
gtest_discover_tests(ego_tests)


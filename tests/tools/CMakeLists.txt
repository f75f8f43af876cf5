add_executable(tools_test tools_test.cpp run_tool_test.cpp vsibench_tools_test.cpp distance_search_test.cpp)
target_link_libraries(tools_test PRIVATE graft_wire graft_metrics GTest::gtest_main)
target_compile_definitions(tools_test PRIVATE GRAFT_SHARED_DIR="${GRAFT_SHARED_DIR}")
gtest_discover_tests(tools_test)

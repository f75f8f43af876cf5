add_executable(query_tests parse_question_test.cpp object_query_test.cpp real_questions_test.cpp fuzz_test.cpp long_text_test.cpp)
target_link_libraries(query_tests PRIVATE graft_wire GTest::gtest_main)
target_compile_definitions(query_tests PRIVATE GRAFT_SHARED_DIR="${GRAFT_SHARED_DIR}")
gtest_discover_tests(query_tests)

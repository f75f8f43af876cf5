add_executable(answer_tests orchestrator_test.cpp vsibench_rules_test.cpp rules_determinacy_test.cpp
                            reply_normalizer_test.cpp
                            reply_normalizer_hostile_test.cpp)
target_link_libraries(answer_tests PRIVATE graft_wire GTest::gtest_main opencv_core opencv_imgcodecs)
target_include_directories(answer_tests PRIVATE ${OpenCV_INCLUDE_DIRS})
target_compile_definitions(answer_tests PRIVATE GRAFT_SHARED_DIR="${GRAFT_SHARED_DIR}"
                                                GRAFT_SAMPLE_DIR="${GRAFT_SAMPLE_DIR}")
gtest_discover_tests(answer_tests)

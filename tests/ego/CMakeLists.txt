add_executable(ego_tests score_test.cpp retrieval_test.cpp)
target_link_libraries(ego_tests PRIVATE graft_ego GTest::gtest_main)
gtest_discover_tests(ego_tests)


# Against generated frames and the bundled sample scene (needs the generator's ray caster).
if(TARGET graft_scenegen)
  add_executable(ego_generated_tests generated_test.cpp)
  target_link_libraries(ego_generated_tests PRIVATE graft_ego graft_scenegen GTest::gtest_main)
  target_compile_definitions(ego_generated_tests PRIVATE GRAFT_SAMPLE_DIR="${GRAFT_SAMPLE_DIR}")
  gtest_discover_tests(ego_generated_tests)
endif()

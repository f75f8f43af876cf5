add_executable(ego_tests score_test.cpp retrieval_test.cpp)
target_link_libraries(ego_tests PRIVATE graft_wire GTest::gtest_main)
gtest_discover_tests(ego_tests)


# Against generated frames and the bundled sample scene (needs the generator's ray caster).
if(TARGET graft_scenegen)
  add_executable(ego_generated_tests generated_test.cpp)
  target_link_libraries(ego_generated_tests PRIVATE graft_ego graft_scenegen GTest::gtest_main)
  target_compile_definitions(ego_generated_tests PRIVATE GRAFT_SAMPLE_DIR="${GRAFT_SAMPLE_DIR}")
  gtest_discover_tests(ego_generated_tests)
endif()

# The four egocentric routes on the real graft-server binary (helpers from tests/server).
if(TARGET graft-server)
  add_executable(ego_routes_test ego_routes_test.cpp)
  target_link_libraries(ego_routes_test PRIVATE graft_server_test_support opencv_core opencv_imgcodecs)
  target_include_directories(ego_routes_test PRIVATE ${OpenCV_INCLUDE_DIRS})
  target_compile_definitions(ego_routes_test PRIVATE
    GRAFT_SAMPLE_DIR="${GRAFT_SAMPLE_DIR}")
  gtest_discover_tests(ego_routes_test DISCOVERY_TIMEOUT 30 PROPERTIES TIMEOUT 120)
endif()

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

# The four egocentric routes on the real graft-server binary (helpers from tests/server).
if(TARGET graft-server)
  set(SERVER_TESTS ${PROJECT_SOURCE_DIR}/tests/server)
  add_executable(ego_routes_test ego_routes_test.cpp)
  target_link_libraries(ego_routes_test PRIVATE graft_server_test_support)
  target_include_directories(ego_routes_test PRIVATE ${SERVER_TESTS} ${OpenCV_INCLUDE_DIRS})
  target_link_libraries(ego_routes_test PRIVATE GTest::gtest_main PkgConfig::HTTPLIB nlohmann_json::nlohmann_json
    Threads::Threads opencv_core opencv_imgcodecs)
  target_compile_definitions(ego_routes_test PRIVATE
    GRAFT_SERVER_BINARY="$<TARGET_FILE:graft-server>"
    GRAFT_CONFIG_FILE="${PROJECT_SOURCE_DIR}/config/graft.json"
    GRAFT_SAMPLE_DIR="${GRAFT_SAMPLE_DIR}")
  add_dependencies(ego_routes_test graft-server)
  gtest_discover_tests(ego_routes_test DISCOVERY_TIMEOUT 30 PROPERTIES TIMEOUT 120)
endif()

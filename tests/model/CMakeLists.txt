# The model client against the real mock-model-server process.
add_executable(model_client_tests test_chat_client.cpp test_mock_model.cpp test_retry_after.cpp test_dialects.cpp)
target_link_libraries(model_client_tests PRIVATE graft_model graft_wire GTest::gtest_main opencv_imgcodecs
                                                 Threads::Threads)
graft_use_mock_model(model_client_tests)
gtest_discover_tests(model_client_tests DISCOVERY_TIMEOUT 30)

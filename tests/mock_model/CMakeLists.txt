# The mock model server: a real HTTP process for tests of anything that talks
# to an OpenAI-compatible model (the model client, the orchestrator, the server).
add_executable(mock-model-server mock_model_server.cpp mock_replies.cpp)
target_link_libraries(mock-model-server PRIVATE PkgConfig::HTTPLIB nlohmann_json::nlohmann_json
                                                Threads::Threads)

# For a test target that starts the mock through mock_process.h.
function(graft_use_mock_model target)
  add_dependencies(${target} mock-model-server)
  target_include_directories(${target} PRIVATE ${CMAKE_CURRENT_FUNCTION_LIST_DIR})
  target_link_libraries(${target} PRIVATE PkgConfig::HTTPLIB nlohmann_json::nlohmann_json)
  target_compile_definitions(${target}
                             PRIVATE GRAFT_MOCK_MODEL_SERVER="$<TARGET_FILE:mock-model-server>")
endfunction()

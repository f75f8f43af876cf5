find_package(OpenSSL REQUIRED)
add_executable(graft graft_cli.cpp cli_options.cpp server_client.cpp benchmark_files.cpp score_command.cpp
                     eval_command.cpp report_command.cpp lmms_eval_output.cpp)
target_include_directories(graft PRIVATE ${OpenCV_INCLUDE_DIRS})
target_link_libraries(graft PRIVATE graft_wire OpenSSL::Crypto ${OpenCV_LIBS} PkgConfig::HTTPLIB nlohmann_json::nlohmann_json Threads::Threads)

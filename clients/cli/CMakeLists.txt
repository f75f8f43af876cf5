add_executable(graft graft_cli.cpp cli_options.cpp server_client.cpp benchmark_files.cpp score_command.cpp
                     eval_command.cpp report_command.cpp)
target_include_directories(graft PRIVATE ${OpenCV_INCLUDE_DIRS})
target_link_libraries(graft PRIVATE graft_metrics ${OpenCV_LIBS} PkgConfig::HTTPLIB nlohmann_json::nlohmann_json Threads::Threads)

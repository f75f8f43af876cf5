add_executable(graft graft_cli.cpp)
target_link_libraries(graft PRIVATE graft_metrics PkgConfig::HTTPLIB nlohmann_json::nlohmann_json Threads::Threads)

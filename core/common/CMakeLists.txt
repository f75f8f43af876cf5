add_library(graft_common INTERFACE)
target_include_directories(graft_common INTERFACE ${PROJECT_SOURCE_DIR}/core)
target_link_libraries(graft_common INTERFACE nlohmann_json::nlohmann_json Eigen3::Eigen)

add_library(graft_common STATIC base64.cpp json_input.cpp route_vocabulary.cpp)
target_include_directories(graft_common PUBLIC ${PROJECT_SOURCE_DIR}/core)
target_link_libraries(graft_common PUBLIC nlohmann_json::nlohmann_json Eigen3::Eigen)

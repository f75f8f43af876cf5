add_library(graft_tools tools.cpp closest_pair.cpp)
target_link_libraries(graft_tools PUBLIC graft_scene)

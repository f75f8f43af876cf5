add_library(graft_tools tools.cpp tool_definitions.cpp)
target_link_libraries(graft_tools PUBLIC graft_scene)

add_library(graft_ego score.cpp retrieval.cpp frames.cpp json.cpp)
target_link_libraries(graft_ego PUBLIC graft_scene)

add_library(graft_metrics metrics.cpp)
target_link_libraries(graft_metrics PUBLIC graft_common)

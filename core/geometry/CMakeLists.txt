add_library(graft_geometry geometry.cpp)
target_link_libraries(graft_geometry PUBLIC graft_common Eigen3::Eigen)

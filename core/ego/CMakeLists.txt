add_library(graft_ego score.cpp retrieval.cpp frames.cpp)
target_link_libraries(graft_ego PUBLIC graft_scene)
# The score is compiled for several instruction sets (score.cpp); none may
# fuse a multiply and an add, so every machine ranks with the same rounding.
if(CMAKE_CXX_COMPILER_ID MATCHES "GNU|Clang")
  set_source_files_properties(score.cpp PROPERTIES COMPILE_OPTIONS -ffp-contract=off)
endif()

add_library(graft_query text_pattern.cpp class_resolver.cpp options.cpp route.cpp parse_question.cpp
            object_query.cpp names.cpp)
target_link_libraries(graft_query PUBLIC graft_scene)

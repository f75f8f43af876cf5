add_library(graft_answer orchestrator.cpp module_call.cpp evidence.cpp rules.cpp determinacy.cpp
            reply_normalizer.cpp)
target_link_libraries(graft_answer PUBLIC graft_query graft_tools graft_bev graft_ego)

# Every JSON reader and writer of the core's types; the modules themselves
# stay free of JSON (tests/wire checks that no other core file includes it).
add_library(graft_wire tools_json.cpp bev_json.cpp bev_request_json.cpp ego_json.cpp query_json.cpp metrics_json.cpp
            answer_json.cpp scene_json.cpp error_json.cpp)
target_link_libraries(graft_wire PUBLIC graft_tools graft_bev graft_ego graft_query graft_answer graft_metrics nlohmann_json::nlohmann_json)

# The model client: its own library so core/ stays free of libcurl.
add_library(graft_mllm chat_client.cpp dialect.cpp dialect_wire.cpp wire_format.cpp http_post.cpp)
target_include_directories(graft_mllm PUBLIC ${PROJECT_SOURCE_DIR}/clients)
target_link_libraries(graft_mllm PUBLIC graft_common PRIVATE CURL::libcurl)

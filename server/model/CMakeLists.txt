# The model client: its own library so core/ stays free of libcurl and the
# server library links it like any other dependency.
add_library(graft_model chat_client.cpp dialect.cpp dialect_wire.cpp wire_format.cpp http_post.cpp
  model_settings.cpp)
target_include_directories(graft_model PUBLIC ${PROJECT_SOURCE_DIR}/server)
target_link_libraries(graft_model PUBLIC graft_common graft_settings PRIVATE CURL::libcurl)

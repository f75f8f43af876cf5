# Everything but main() is a library, so tests can check config parsing and
# routing in process as well as through the real binary. Every server/*.cpp is
# part of it: a module adds its routes_<module>.cpp without editing this file.
file(GLOB GRAFT_SERVER_SOURCES CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/*.cpp")
list(REMOVE_ITEM GRAFT_SERVER_SOURCES "${CMAKE_CURRENT_SOURCE_DIR}/main.cpp")
add_library(graft_server_lib STATIC ${GRAFT_SERVER_SOURCES})
target_include_directories(graft_server_lib PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
# graft_mllm: the model client (clients/mllm), used by the answer route;
# zlib: gzip request bodies, inflated by the intake within the body limit;
# OpenSSL's libcrypto: SHA-256 and the constant-time compare of inbound API keys.
find_package(ZLIB REQUIRED)
find_package(OpenSSL REQUIRED)
target_link_libraries(graft_server_lib PUBLIC graft_core graft_mllm PkgConfig::HTTPLIB Threads::Threads
  PRIVATE ZLIB::ZLIB OpenSSL::Crypto)

add_executable(graft-server main.cpp)
target_link_libraries(graft-server PRIVATE graft_server_lib)
target_compile_definitions(graft-server PRIVATE
  GRAFT_DEFAULT_CONFIG="${PROJECT_SOURCE_DIR}/config/graft.json"
  GRAFT_SAMPLE_DIR="${GRAFT_SAMPLE_DIR}")
# The version graft_build_info reports on /metrics.
target_compile_definitions(graft_server_lib PRIVATE GRAFT_VERSION="${PROJECT_VERSION}")

# Everything but main() is a library, so tests can check config parsing and
# routing in process as well as through the real binary. Every server/*.cpp is
# part of it: a module adds its routes_<module>.cpp without editing this file.
# graft_settings: the config's section reader, which the model client reads its section with too.
add_library(graft_settings STATIC settings_section.cpp)
target_include_directories(graft_settings PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(graft_settings PUBLIC graft_common)
add_subdirectory(model)
file(GLOB GRAFT_SERVER_SOURCES CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/*.cpp"
     "${CMAKE_CURRENT_SOURCE_DIR}/http/*.cpp")
list(REMOVE_ITEM GRAFT_SERVER_SOURCES "${CMAKE_CURRENT_SOURCE_DIR}/main.cpp"
     "${CMAKE_CURRENT_SOURCE_DIR}/settings_section.cpp")
add_library(graft_server_lib STATIC ${GRAFT_SERVER_SOURCES})
target_include_directories(graft_server_lib PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
# graft_model: the model client (server/model), used by the answer route;
# zlib: gzip request bodies, inflated by the intake within the body limit;
# OpenSSL's libcrypto: SHA-256 and the constant-time compare of inbound API keys;
# hiredis: the client of the shared scene store (live.store redis).
find_package(OpenSSL REQUIRED)
target_link_libraries(graft_server_lib PUBLIC graft_core graft_model PkgConfig::HTTPLIB Threads::Threads
  PRIVATE ZLIB::ZLIB OpenSSL::Crypto PkgConfig::HIREDIS)

# The inspector page and the API description, built into the binary.
set(GRAFT_ASSETS
  "/|${CMAKE_CURRENT_SOURCE_DIR}/inspector/index.html"
  "/inspector/inspector.js|${CMAKE_CURRENT_SOURCE_DIR}/inspector/inspector.js"
  "/inspector/inspector.css|${CMAKE_CURRENT_SOURCE_DIR}/inspector/inspector.css"
  "/openapi.yaml|${PROJECT_SOURCE_DIR}/openapi/openapi.yaml")
set(GRAFT_ASSET_FILES "")
foreach(asset IN LISTS GRAFT_ASSETS)
  string(REPLACE "|" ";" parts "${asset}")
  list(GET parts 1 file)
  list(APPEND GRAFT_ASSET_FILES "${file}")
endforeach()
# The list goes to the script in a file: on a command line its ';' would split it.
file(WRITE "${CMAKE_CURRENT_BINARY_DIR}/embedded_assets_list.cmake" "set(ASSETS \"${GRAFT_ASSETS}\")\n")
add_custom_command(
  OUTPUT "${CMAKE_CURRENT_BINARY_DIR}/embedded_assets.cpp"
  COMMAND ${CMAKE_COMMAND} "-DOUT=${CMAKE_CURRENT_BINARY_DIR}/embedded_assets.cpp"
          "-DLIST=${CMAKE_CURRENT_BINARY_DIR}/embedded_assets_list.cmake"
          -P "${CMAKE_CURRENT_SOURCE_DIR}/embed_assets.cmake"
  DEPENDS ${GRAFT_ASSET_FILES} "${CMAKE_CURRENT_SOURCE_DIR}/embed_assets.cmake"
          "${CMAKE_CURRENT_BINARY_DIR}/embedded_assets_list.cmake"
  COMMENT "Embedding the inspector page and openapi.yaml")
target_sources(graft_server_lib PRIVATE "${CMAKE_CURRENT_BINARY_DIR}/embedded_assets.cpp")

add_executable(graft-server main.cpp)
target_link_libraries(graft-server PRIVATE graft_server_lib)
target_compile_definitions(graft-server PRIVATE
  GRAFT_DEFAULT_CONFIG="${PROJECT_SOURCE_DIR}/config/graft.json"
  GRAFT_SAMPLE_DIR="${GRAFT_SAMPLE_DIR}")
# The version graft_build_info reports on /metrics.
target_compile_definitions(graft_server_lib PRIVATE GRAFT_VERSION="${PROJECT_VERSION}")

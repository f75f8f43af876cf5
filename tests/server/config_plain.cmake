# Fails when server/config.h reaches cpp-httplib through its includes: the
# config is plain settings, read and checked without the HTTP library (the
# front door's body rules reach the intake as a function, not a setting).
# Run as: cmake -DREPO_DIR=<repo> -P config_plain.cmake
cmake_minimum_required(VERSION 3.16)
if(NOT REPO_DIR OR NOT EXISTS "${REPO_DIR}/server/config.h")
  message(FATAL_ERROR "REPO_DIR must name the repository (got '${REPO_DIR}')")
endif()
get_filename_component(repo "${REPO_DIR}" ABSOLUTE)

include("${CMAKE_CURRENT_LIST_DIR}/../support/include_reach.cmake")
include_reach(LEAKS leaks REACHED reached ROOTS "${repo}/server/config.h" DIRS "${repo}/server" "${repo}/core"
              BASE "${repo}" FORBIDDEN "^httplib\\.h$")
list(LENGTH reached walked)
if(walked LESS 10)
  message(FATAL_ERROR "only ${walked} headers reached from server/config.h: is REPO_DIR the repository?")
endif()
if(leaks)
  list(JOIN leaks "\n  " listed)
  message(FATAL_ERROR "server/config.h reaches httplib:\n  ${listed}")
endif()
message(STATUS "${walked} headers reached from server/config.h, none reaching httplib")

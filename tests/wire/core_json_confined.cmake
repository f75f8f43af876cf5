# Fails when JSON leaks out of its two places in core: the wire layer
# (core/wire) and the bounded reader (core/common/json_input.*). The modules
# compute on typed values, and JSON is read and written only at the edge.
#
# Two checks:
# - no core file outside those two includes nlohmann/;
# - no public module header reaches JSON through its includes: neither
#   core/<module>/<module>.h (core/common, which has none, counts each of its
#   headers but json_input.h) nor any core header those include, transitively,
#   may include nlohmann/ or common/json_input.h. What they need of the reader
#   without JSON (json_input::Limits, InputError) is in common/json_limits.h.
#
# The scene file parsers (JSON documents -> Scene: parse_scenes, the native
# writer, parse_frames, the Spark-DSG, manifest and detection readers) stay in
# the scene module, in its internal headers (scene/scene_documents.h, ...),
# which include the bounded reader: loading a scene file is the scene module's
# own work (SceneStore, load_scene_file, the clients that read files), the
# wire layer sits above core and speaks requests and replies, and what the
# rule forbids is a nlohmann include, not a reader of files. The second check
# keeps those internal headers behind the module's .cpp files and the edge.
#
# Run as: cmake -DCORE_DIR=<repo>/core -P core_json_confined.cmake
cmake_minimum_required(VERSION 3.16)
if(NOT CORE_DIR OR NOT IS_DIRECTORY "${CORE_DIR}")
  message(FATAL_ERROR "CORE_DIR must name the core folder (got '${CORE_DIR}')")
endif()

set(include_line "^[ \t]*#[ \t]*include[ \t]*[<\"]")

# ---- 1. No nlohmann include outside the wire layer and the bounded reader.
file(GLOB_RECURSE sources RELATIVE "${CORE_DIR}" "${CORE_DIR}/*.h" "${CORE_DIR}/*.hpp" "${CORE_DIR}/*.cpp")
set(checked 0)
set(offenders "")
foreach(source IN LISTS sources)
  if(source MATCHES "^wire/" OR source MATCHES "^common/json_input\\.(h|cpp)$")
    continue()
  endif()
  math(EXPR checked "${checked} + 1")
  file(STRINGS "${CORE_DIR}/${source}" includes REGEX "${include_line}nlohmann/")
  if(includes)
    list(APPEND offenders "${source}")
  endif()
endforeach()

if(checked LESS 50)
  message(FATAL_ERROR "only ${checked} core files found under ${CORE_DIR}: is CORE_DIR the core folder?")
endif()
if(offenders)
  list(JOIN offenders "\n  core/" listed)
  message(FATAL_ERROR "core files outside the wire layer include nlohmann/json "
                      "(move their JSON to core/wire):\n  core/${listed}")
endif()

# ---- 2. No public module header reaches JSON, transitively.
set(public_headers "")
file(GLOB modules RELATIVE "${CORE_DIR}" LIST_DIRECTORIES true "${CORE_DIR}/*")
foreach(module IN LISTS modules)
  if(NOT module STREQUAL "wire" AND EXISTS "${CORE_DIR}/${module}/${module}.h")
    list(APPEND public_headers "${CORE_DIR}/${module}/${module}.h")
  endif()
endforeach()
file(GLOB common_headers "${CORE_DIR}/common/*.h")
list(REMOVE_ITEM common_headers "${CORE_DIR}/common/json_input.h")
list(APPEND public_headers ${common_headers})
list(LENGTH public_headers roots)
if(roots LESS 10)
  message(FATAL_ERROR "only ${roots} public headers found under ${CORE_DIR}: ${public_headers}")
endif()

include("${CMAKE_CURRENT_LIST_DIR}/../support/include_reach.cmake")
get_filename_component(repo "${CORE_DIR}/.." ABSOLUTE)
include_reach(LEAKS leaks REACHED reached ROOTS ${public_headers} DIRS "${CORE_DIR}" BASE "${repo}"
              FORBIDDEN "^nlohmann/" STOP_AT "${CORE_DIR}/common/json_input.h")
list(LENGTH reached walked)
if(leaks)
  list(JOIN leaks "\n  " listed)
  message(FATAL_ERROR "public module headers reach JSON (include common/json_limits.h for Limits and "
                      "InputError; move JSON-taking declarations to the module's internal headers or "
                      "core/wire):\n  ${listed}")
endif()
message(STATUS "${checked} core files checked: JSON only in core/wire and core/common/json_input; "
               "${walked} headers reached from ${roots} public ones, none reaching JSON")

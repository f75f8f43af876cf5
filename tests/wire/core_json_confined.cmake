# Fails when a core file outside the wire layer (core/wire) and the bounded
# reader (core/common/json_input.*) includes nlohmann/json: the modules
# compute on typed values, and JSON is read and written only at the edge.
# Run as: cmake -DCORE_DIR=<repo>/core -P core_json_confined.cmake
cmake_minimum_required(VERSION 3.16)
if(NOT CORE_DIR OR NOT IS_DIRECTORY "${CORE_DIR}")
  message(FATAL_ERROR "CORE_DIR must name the core folder (got '${CORE_DIR}')")
endif()

file(GLOB_RECURSE sources RELATIVE "${CORE_DIR}" "${CORE_DIR}/*.h" "${CORE_DIR}/*.hpp" "${CORE_DIR}/*.cpp")
set(checked 0)
set(offenders "")
foreach(source IN LISTS sources)
  if(source MATCHES "^wire/" OR source MATCHES "^common/json_input\\.(h|cpp)$")
    continue()
  endif()
  math(EXPR checked "${checked} + 1")
  file(STRINGS "${CORE_DIR}/${source}" includes REGEX "^[ \t]*#[ \t]*include[ \t]*[<\"]nlohmann/")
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
message(STATUS "${checked} core files checked: JSON only in core/wire and core/common/json_input")

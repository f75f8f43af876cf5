# JSON stays at the edge: no core file outside core/wire includes nlohmann/json.
add_test(NAME core_json_confined
         COMMAND ${CMAKE_COMMAND} -DCORE_DIR=${PROJECT_SOURCE_DIR}/core -P ${CMAKE_CURRENT_SOURCE_DIR}/core_json_confined.cmake)

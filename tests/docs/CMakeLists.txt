# docs/CONFIGURATION.md's settings tables are what scripts/config-reference.py
# generates from openapi/config.schema.json and config/graft.json (standard
# library Python only).
add_test(NAME config_reference
  COMMAND python3 ${CMAKE_CURRENT_SOURCE_DIR}/config_reference_test.py --repo ${PROJECT_SOURCE_DIR})
set_tests_properties(config_reference PROPERTIES TIMEOUT 60)

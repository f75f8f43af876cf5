# Black-box tests start the real graft-server binary; the config tests link
# the server library in process.

# What the black-box suites share (the server process runner, the config
# fixtures), compiled once; tests/ego and tests/clients link it too.
add_library(graft_server_test_support STATIC fixtures.cpp server_process.cpp)
target_include_directories(graft_server_test_support PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
# Every suite that links it starts the real binary, so the binary, its path and
# the default config come with it.
target_link_libraries(graft_server_test_support PUBLIC GTest::gtest_main PkgConfig::HTTPLIB
  nlohmann_json::nlohmann_json Threads::Threads)
target_compile_definitions(graft_server_test_support PUBLIC
  GRAFT_SERVER_BINARY="$<TARGET_FILE:graft-server>"
  GRAFT_CONFIG_FILE="${PROJECT_SOURCE_DIR}/config/graft.json")
add_dependencies(graft_server_test_support graft-server)

# Scenes added, replaced and removed while serving; tar builds the folder uploads.
add_executable(live_scenes_test live_scenes_test.cpp)
target_link_libraries(live_scenes_test PRIVATE graft_server_test_support)
gtest_discover_tests(live_scenes_test DISCOVERY_TIMEOUT 30 PROPERTIES TIMEOUT 300)

# Live scenes shared by replicas through a real redis-server (Debian's; the
# tests start it on a free loopback port).
add_executable(shared_scenes_test shared_scenes_test.cpp)
target_link_libraries(shared_scenes_test PRIVATE graft_server_test_support)
# running_in_ci (shared_data.h) turns a missing redis-server into a failure under CI=true.
target_compile_definitions(shared_scenes_test PRIVATE GRAFT_SHARED_DIR="${GRAFT_SHARED_DIR}")
gtest_discover_tests(shared_scenes_test DISCOVERY_TIMEOUT 30 PROPERTIES TIMEOUT 300)

add_executable(server_test server_test.cpp)
target_link_libraries(server_test PRIVATE graft_server_test_support)
gtest_discover_tests(server_test DISCOVERY_TIMEOUT 30 PROPERTIES TIMEOUT 120)

# Hostile HTTP-level input over raw sockets (framing, codings, floods, slow
# clients); zlib builds the gzip bodies.
find_package(ZLIB REQUIRED)
add_executable(http_intake_test http_intake_test.cpp)
target_link_libraries(http_intake_test PRIVATE graft_server_test_support ZLIB::ZLIB)
gtest_discover_tests(http_intake_test DISCOVERY_TIMEOUT 30 PROPERTIES TIMEOUT 300)

# The BEV routes (owned with core/bev); PNGs decoded with OpenCV, base64 from graft_common.
add_executable(bev_routes_test bev_routes_test.cpp)
target_link_libraries(bev_routes_test PRIVATE graft_server_test_support graft_common opencv_core opencv_imgcodecs)
target_include_directories(bev_routes_test PRIVATE ${OpenCV_INCLUDE_DIRS})
gtest_discover_tests(bev_routes_test DISCOVERY_TIMEOUT 30 PROPERTIES TIMEOUT 120)

# The failure -> HTTP mapping, unit by unit (a stray JSON exception cannot be
# provoked through the real routes, whose bodies go through the bounded reader).
add_executable(error_mapping_test error_mapping_test.cpp)
target_link_libraries(error_mapping_test PRIVATE graft_server_lib GTest::gtest_main)
gtest_discover_tests(error_mapping_test)

add_executable(server_config_test config_test.cpp)
target_link_libraries(server_config_test PRIVATE graft_server_test_support graft_server_lib)
gtest_discover_tests(server_config_test DISCOVERY_TIMEOUT 30)
# config.h is plain settings: its includes never reach httplib.
add_test(NAME server_config_plain
         COMMAND ${CMAKE_COMMAND} -DREPO_DIR=${PROJECT_SOURCE_DIR} -P ${CMAKE_CURRENT_SOURCE_DIR}/config_plain.cmake)

# Lints openapi/openapi.yaml with the pinned @redocly/cli; until
# `npm ci --prefix openapi` has installed it: skipped (77), failed under CI=true.
add_test(NAME openapi_lint COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/openapi_lint.sh ${PROJECT_SOURCE_DIR}/openapi)
set_tests_properties(openapi_lint PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 120)

# The response recorder (scripts/record-responses.py) recording the built
# server twice and finding both recordings identical.
add_test(NAME record_responses_deterministic
         COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/record_responses_test.sh $<TARGET_FILE:graft-server>
                 $<TARGET_FILE:mock-model-server> ${GRAFT_SHARED_DIR})
set_tests_properties(record_responses_deterministic PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 300)

# /v1/answer end to end: the real server with a real mock model server behind it.
add_executable(answer_routes_test answer_routes_test.cpp model_dialect_test.cpp)
target_link_libraries(answer_routes_test PRIVATE graft_server_test_support)
target_compile_definitions(answer_routes_test PRIVATE
  GRAFT_SAMPLE_DIR="${GRAFT_SAMPLE_DIR}")
graft_use_mock_model(answer_routes_test)
gtest_discover_tests(answer_routes_test DISCOVERY_TIMEOUT 30 PROPERTIES TIMEOUT 120)

# Hostile JSON across every route family, model replies from the real mock
# model server and scene files: the real binary refuses each one by origin.
add_executable(hostile_json_test hostile_json_test.cpp)
target_link_libraries(hostile_json_test PRIVATE graft_server_test_support)
graft_use_mock_model(hostile_json_test)
gtest_discover_tests(hostile_json_test DISCOVERY_TIMEOUT 30 PROPERTIES TIMEOUT 300)

# Connection behaviour of the real binary: concurrency, keep-alive, write
# timeout, access_log off.
add_executable(server_connection_test connection_test.cpp)
target_link_libraries(server_connection_test PRIVATE graft_server_test_support)
gtest_discover_tests(server_connection_test DISCOVERY_TIMEOUT 30 PROPERTIES TIMEOUT 120)

# --set and GRAFT__SECTION__KEY overrides, in process and through the binary.
add_executable(config_overrides_test config_overrides_test.cpp)
target_link_libraries(config_overrides_test PRIVATE graft_server_test_support graft_server_lib)
gtest_discover_tests(config_overrides_test DISCOVERY_TIMEOUT 30 PROPERTIES TIMEOUT 120)

# Every described operation x {no key, wrong key, API key, admin key} on the
# real binary, each cell answering as the operation's access demands.
add_executable(access_matrix_test access_matrix_test.cpp)
target_link_libraries(access_matrix_test PRIVATE graft_server_test_support)
target_compile_definitions(access_matrix_test PRIVATE GRAFT_SAMPLE_DIR="${GRAFT_SAMPLE_DIR}")
gtest_discover_tests(access_matrix_test DISCOVERY_TIMEOUT 30 PROPERTIES TIMEOUT 120)

# Real replies of every operation checked against openapi/openapi.yaml by
# openapi/check_responses.mjs (node, pinned ajv + yaml: `npm ci --prefix openapi`);
# skipped without them, failed under CI=true.
add_executable(openapi_responses_test openapi_responses_test.cpp)
target_link_libraries(openapi_responses_test PRIVATE graft_server_test_support graft_server_lib)
target_compile_definitions(openapi_responses_test PRIVATE
  GRAFT_SAMPLE_DIR="${GRAFT_SAMPLE_DIR}"
  GRAFT_OPENAPI_DIR="${PROJECT_SOURCE_DIR}/openapi"
  GRAFT_SHARED_DIR="${GRAFT_SHARED_DIR}")
graft_use_mock_model(openapi_responses_test)
gtest_discover_tests(openapi_responses_test DISCOVERY_TIMEOUT 30 PROPERTIES TIMEOUT 300)

# openapi/config.schema.json and the binary refuse the same broken configs and
# accept config/graft.json (ajv from `npm ci --prefix openapi`).
add_executable(config_schema_test config_schema_test.cpp)
target_link_libraries(config_schema_test PRIVATE graft_server_test_support)
target_compile_definitions(config_schema_test PRIVATE
  GRAFT_OPENAPI_DIR="${PROJECT_SOURCE_DIR}/openapi"
  GRAFT_SHARED_DIR="${GRAFT_SHARED_DIR}")
gtest_discover_tests(config_schema_test DISCOVERY_TIMEOUT 30 PROPERTIES TIMEOUT 120)

# model.max_concurrent / model.max_queue: the real server with a slow real mock model.
add_executable(model_gate_test model_gate_test.cpp)
target_link_libraries(model_gate_test PRIVATE graft_server_test_support)
target_compile_definitions(model_gate_test PRIVATE
  GRAFT_SAMPLE_DIR="${GRAFT_SAMPLE_DIR}")
graft_use_mock_model(model_gate_test)
gtest_discover_tests(model_gate_test DISCOVERY_TIMEOUT 30 PROPERTIES TIMEOUT 120)

# Inbound API keys, the start-up rule off loopback, the Host allow-list, CORS
# and request ids (forwarded to the real mock model), through the real binary.
add_executable(access_policy_test access_policy_test.cpp)
target_link_libraries(access_policy_test PRIVATE graft_server_test_support)
target_compile_definitions(access_policy_test PRIVATE GRAFT_SAMPLE_DIR="${GRAFT_SAMPLE_DIR}")
graft_use_mock_model(access_policy_test)
gtest_discover_tests(access_policy_test DISCOVERY_TIMEOUT 30 PROPERTIES TIMEOUT 180)

# GET /metrics after real traffic (and real model calls against the mock),
# checked line by line against the exposition format, and by promtool where
# it is installed; the label escaping in process.
add_executable(prometheus_metrics_test prometheus_metrics_test.cpp)
target_link_libraries(prometheus_metrics_test PRIVATE graft_server_test_support graft_server_lib)
target_compile_definitions(prometheus_metrics_test PRIVATE GRAFT_SAMPLE_DIR="${GRAFT_SAMPLE_DIR}")
graft_use_mock_model(prometheus_metrics_test)
gtest_discover_tests(prometheus_metrics_test DISCOVERY_TIMEOUT 30 PROPERTIES TIMEOUT 180)

# POST /mcp: the official MCP TypeScript SDK against the real binary
# (openapi/mcp_check.mjs, pinned with the other node tooling) and raw JSON-RPC.
add_executable(mcp_test mcp_test.cpp)
target_link_libraries(mcp_test PRIVATE graft_server_test_support)
target_compile_definitions(mcp_test PRIVATE
  GRAFT_SAMPLE_DIR="${GRAFT_SAMPLE_DIR}"
  GRAFT_OPENAPI_DIR="${PROJECT_SOURCE_DIR}/openapi"
  GRAFT_SHARED_DIR="${GRAFT_SHARED_DIR}")
gtest_discover_tests(mcp_test DISCOVERY_TIMEOUT 30 PROPERTIES TIMEOUT 120)

# The operation catalog is the only list of operations: the served OpenAPI
# document (openapi/catalog_check.mjs), MCP's tools/list, /v1/tools and the
# model's routing functions against the catalog the server library builds.
add_executable(catalog_test catalog_test.cpp)
target_link_libraries(catalog_test PRIVATE graft_server_test_support graft_server_lib)
target_compile_definitions(catalog_test PRIVATE
  GRAFT_SAMPLE_DIR="${GRAFT_SAMPLE_DIR}"
  GRAFT_OPENAPI_DIR="${PROJECT_SOURCE_DIR}/openapi"
  GRAFT_SHARED_DIR="${GRAFT_SHARED_DIR}")
gtest_discover_tests(catalog_test DISCOVERY_TIMEOUT 30 PROPERTIES TIMEOUT 120)

# GET / (the inspector) in headless Chromium via puppeteer-core (openapi/
# inspector_check.mjs), and the embedded files byte for byte.
add_executable(inspector_test inspector_test.cpp)
target_link_libraries(inspector_test PRIVATE graft_server_test_support)
target_compile_definitions(inspector_test PRIVATE
  GRAFT_SAMPLE_DIR="${GRAFT_SAMPLE_DIR}"
  GRAFT_OPENAPI_DIR="${PROJECT_SOURCE_DIR}/openapi"
  GRAFT_INSPECTOR_DIR="${PROJECT_SOURCE_DIR}/server/inspector"
  GRAFT_TEST_OUTPUT_DIR="${CMAKE_BINARY_DIR}/test-output/inspector"
  GRAFT_SHARED_DIR="${GRAFT_SHARED_DIR}")
gtest_discover_tests(inspector_test DISCOVERY_TIMEOUT 30 PROPERTIES TIMEOUT 180)

# POST /v1/chat/completions and GET /v1/models: the official openai npm
# package (openapi/openai_check.mjs, pinned with the other node tooling)
# against the real binary and the real mock model, and the raw replies.
add_executable(chat_completions_test chat_completions_test.cpp)
target_link_libraries(chat_completions_test PRIVATE graft_server_test_support)
target_compile_definitions(chat_completions_test PRIVATE
  GRAFT_SAMPLE_DIR="${GRAFT_SAMPLE_DIR}"
  GRAFT_OPENAPI_DIR="${PROJECT_SOURCE_DIR}/openapi"
  GRAFT_SHARED_DIR="${GRAFT_SHARED_DIR}")
graft_use_mock_model(chat_completions_test)
gtest_discover_tests(chat_completions_test DISCOVERY_TIMEOUT 30 PROPERTIES TIMEOUT 180)
# The event loop under held, silent and trickling connections, the caps, the
# header deadline and the drain; the drain's model calls go to the mock model.
add_executable(event_loop_test event_loop_test.cpp)
target_link_libraries(event_loop_test PRIVATE graft_server_test_support)
target_compile_definitions(event_loop_test PRIVATE GRAFT_SAMPLE_DIR="${GRAFT_SAMPLE_DIR}")
graft_use_mock_model(event_loop_test)
gtest_discover_tests(event_loop_test DISCOVERY_TIMEOUT 30 PROPERTIES TIMEOUT 300)

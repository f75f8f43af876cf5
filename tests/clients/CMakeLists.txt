# `graft eval` end to end: the real CLI against the real server on the shared VSI-Bench scenes.
add_executable(graft_eval_test graft_eval_test.cpp)
target_link_libraries(graft_eval_test PRIVATE graft_server_test_support)
target_compile_definitions(graft_eval_test PRIVATE
  GRAFT_CLI_BINARY="$<TARGET_FILE:graft>"
  GRAFT_SCENEGEN_BINARY="$<TARGET_FILE:graft-scenegen>"
  GRAFT_SHARED_DIR="${GRAFT_SHARED_DIR}")
add_dependencies(graft_eval_test graft graft-scenegen)
gtest_discover_tests(graft_eval_test DISCOVERY_TIMEOUT 30 PROPERTIES TIMEOUT 300)

# The `graft` CLI (ask, score, report, usage errors) and graft-scenegen, run as the real binaries.
add_executable(client_commands_test cli_test.cpp scenegen_test.cpp score_test.cpp report_test.cpp)
target_link_libraries(client_commands_test PRIVATE graft_server_test_support)
target_compile_definitions(client_commands_test PRIVATE
  GRAFT_CLI_BINARY="$<TARGET_FILE:graft>"
  GRAFT_SCENEGEN_BINARY="$<TARGET_FILE:graft-scenegen>"
  GRAFT_CLI_FIXTURES="${CMAKE_CURRENT_SOURCE_DIR}/fixtures"
  GRAFT_SAMPLE_DIR="${GRAFT_SAMPLE_DIR}")
add_dependencies(client_commands_test graft graft-scenegen)
gtest_discover_tests(client_commands_test DISCOVERY_TIMEOUT 30 PROPERTIES TIMEOUT 300)

# The sample apartment exported to every imported format and loaded back: the same answers.
add_executable(export_agreement_test export_agreement_test.cpp)
target_link_libraries(export_agreement_test PRIVATE graft_scenegen graft_tools graft_bev graft_ego GTest::gtest_main)
target_compile_definitions(export_agreement_test PRIVATE GRAFT_SAMPLE_DIR="${GRAFT_SAMPLE_DIR}")
gtest_discover_tests(export_agreement_test)
# `graft eval` on ScanQA-format questions: the real CLI, the real server on the
# sample apartment, the mock model; back-pressure from a stand-in server.
add_executable(eval_scanqa_test eval_scanqa_test.cpp)
target_link_libraries(eval_scanqa_test PRIVATE graft_server_test_support)
target_compile_definitions(eval_scanqa_test PRIVATE
  GRAFT_CLI_BINARY="$<TARGET_FILE:graft>"
  GRAFT_CLI_FIXTURES="${CMAKE_CURRENT_SOURCE_DIR}/fixtures"
  GRAFT_SAMPLE_DIR="${GRAFT_SAMPLE_DIR}")
graft_use_mock_model(eval_scanqa_test)
add_dependencies(eval_scanqa_test graft)
gtest_discover_tests(eval_scanqa_test DISCOVERY_TIMEOUT 30 PROPERTIES TIMEOUT 300)

# graft-bev-sheet run as the real binary on the sample and VSI-Bench scenes; its cells re-rendered by the library.
add_executable(bev_sheet_test bev_sheet_test.cpp)
target_link_libraries(bev_sheet_test PRIVATE graft_server_test_support graft_wire opencv_core opencv_imgcodecs)
target_include_directories(bev_sheet_test PRIVATE ${OpenCV_INCLUDE_DIRS})
target_compile_definitions(bev_sheet_test PRIVATE
  GRAFT_BEV_SHEET_BINARY="$<TARGET_FILE:graft-bev-sheet>"
  GRAFT_SAMPLE_DIR="${GRAFT_SAMPLE_DIR}"
  GRAFT_SHARED_DIR="${GRAFT_SHARED_DIR}")
add_dependencies(bev_sheet_test graft-bev-sheet)
gtest_discover_tests(bev_sheet_test DISCOVERY_TIMEOUT 30 PROPERTIES TIMEOUT 300)

# The Python client (clients/python) against the real server and stub servers,
# under Debian's interpreter where there is one; then `pip install clients/python`
# offline in a venv, under pyenv's Pythons and on Debian's python3 (test_install.py,
# each variant skipped with its reason where its Python is absent).
find_program(GRAFT_SYSTEM_PYTHON NAMES python3 PATHS /usr/bin NO_DEFAULT_PATH)
if(NOT GRAFT_SYSTEM_PYTHON)
  find_program(GRAFT_SYSTEM_PYTHON NAMES python3 REQUIRED)
endif()
add_test(NAME python_client
         COMMAND ${GRAFT_SYSTEM_PYTHON} -m unittest discover -s ${PROJECT_SOURCE_DIR}/clients/python/tests -p "test_[ct]*.py" -v)
set_tests_properties(python_client PROPERTIES TIMEOUT 180 ENVIRONMENT
  "PYTHONPATH=${PROJECT_SOURCE_DIR}/clients/python;GRAFT_SERVER_BINARY=$<TARGET_FILE:graft-server>;GRAFT_MOCK_MODEL_BINARY=$<TARGET_FILE:mock-model-server>;GRAFT_CONFIG_FILE=${PROJECT_SOURCE_DIR}/config/graft.json;GRAFT_SAMPLE_DIR=${GRAFT_SAMPLE_DIR}")
add_test(NAME python_client_install
         COMMAND ${GRAFT_SYSTEM_PYTHON} -m unittest discover -s ${PROJECT_SOURCE_DIR}/clients/python/tests -p "test_install.py" -v)
set_tests_properties(python_client_install PROPERTIES TIMEOUT 600)

# GraFT's lmms-eval files read the way lmms-eval's table printer reads them
# (standard library only; see the test's docstring for what it mirrors).
add_test(NAME lmms_eval_reads_graft_files
         COMMAND ${GRAFT_SYSTEM_PYTHON} -m unittest discover -s ${CMAKE_CURRENT_SOURCE_DIR}/lmms_eval -v)
set_tests_properties(lmms_eval_reads_graft_files PROPERTIES TIMEOUT 60 ENVIRONMENT
  "GRAFT_CLI_BINARY=$<TARGET_FILE:graft>;GRAFT_CLI_FIXTURES=${CMAKE_CURRENT_SOURCE_DIR}/fixtures")

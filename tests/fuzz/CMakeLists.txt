# libFuzzer targets, one per file (configure with -DGRAFT_FUZZ=ON; scripts/fuzz.sh
# builds the `graft_fuzzers` target and runs each fuzz_<name> on corpus/<name>).
add_custom_target(graft_fuzzers)

add_library(graft_fuzz_support STATIC fuzz_support.cpp)
target_link_libraries(graft_fuzz_support PUBLIC graft_ego)
target_compile_definitions(graft_fuzz_support PRIVATE GRAFT_SAMPLE_DIR="${GRAFT_SAMPLE_DIR}")

# The route targets dispatch in process through the server's Router.
add_library(graft_fuzz_routes STATIC route_fuzzing.cpp)
target_link_libraries(graft_fuzz_routes PUBLIC graft_fuzz_support graft_server_lib)
target_compile_definitions(graft_fuzz_routes PRIVATE
  GRAFT_SAMPLE_DIR="${GRAFT_SAMPLE_DIR}"
  GRAFT_DEFAULT_CONFIG="${PROJECT_SOURCE_DIR}/config/graft.json")

function(graft_fuzzer name)
  add_executable(fuzz_${name} fuzz_${name}.cpp)
  target_link_libraries(fuzz_${name} PRIVATE ${ARGN})
  target_link_options(fuzz_${name} PRIVATE -fsanitize=fuzzer)
  add_dependencies(graft_fuzzers fuzz_${name})
endfunction()

graft_fuzzer(json_input graft_common)
graft_fuzzer(question graft_fuzz_support graft_wire)
graft_fuzzer(reply_normalizer graft_fuzz_support graft_answer)
graft_fuzzer(scene_loader graft_fuzz_support graft_wire)
graft_fuzzer(tar_archive graft_fuzz_support)
graft_fuzzer(detections graft_fuzz_support)
graft_fuzzer(frames_append graft_fuzz_support)
graft_fuzzer(http_intake graft_fuzz_support graft_server_lib)
graft_fuzzer(upload_confinement graft_fuzz_support graft_server_lib ${CMAKE_DL_LIBS})
foreach(family tools bev ego scenes answer mcp chat)
  graft_fuzzer(routes_${family} graft_fuzz_routes)
endforeach()

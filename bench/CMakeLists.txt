file(GLOB GRAFT_BENCH_SOURCES CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/bench_*.cpp")
foreach(src ${GRAFT_BENCH_SOURCES})
  get_filename_component(name ${src} NAME_WE)
  add_executable(${name} ${src})
  target_link_libraries(${name} PRIVATE graft_core benchmark::benchmark)
  target_compile_definitions(${name} PRIVATE GRAFT_SHARED_DIR="${GRAFT_SHARED_DIR}" GRAFT_SAMPLE_DIR="${GRAFT_SAMPLE_DIR}")
endforeach()

# The bare cpp-httplib server that bench/load/scale.sh measures as the floor.
add_executable(load-floor-server load/floor_server.cpp)
target_link_libraries(load-floor-server PRIVATE PkgConfig::HTTPLIB Threads::Threads)

# bench_live measures the server's scene registry, so it links the server library.
target_link_libraries(bench_live PRIVATE graft_server_lib)

# bench_model_client calls the real mock model server through the model client.
target_link_libraries(bench_model_client PRIVATE graft_model)
graft_use_mock_model(bench_model_client)

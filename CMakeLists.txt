cmake_minimum_required(VERSION 3.18)

# libFuzzer targets (tests/fuzz, run by scripts/fuzz.sh) need clang; the normal
# build stays with the default compiler. Use a build folder of its own.
option(GRAFT_FUZZ "build the libFuzzer targets with clang, ASan and UBSan" OFF)
# OFF builds the programs only (the server, the clients and the mock model
# server): no test, benchmark or GoogleTest, so a test-only dependency never
# breaks an image build.
option(BUILD_TESTING "build the tests and benchmarks" ON)
if(GRAFT_FUZZ AND NOT CMAKE_CXX_COMPILER)
  set(CMAKE_CXX_COMPILER clang++)
endif()

project(graft_server VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
add_compile_options(-Wall -Wextra)
if(GRAFT_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "GRAFT_FUZZ needs clang (-DCMAKE_CXX_COMPILER=clang++)")
  endif()
  # Every library is instrumented for coverage and checked by ASan and UBSan;
  # only the fuzz targets link libFuzzer's main. Any UB report stops the run.
  # -O1 with line tables only (as libFuzzer's own docs build): quicker to
  # compile than -O2 -g, and stack traces still name file and line.
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-sanitize-recover=all
                      -fno-omit-frame-pointer -O1 -gline-tables-only)
  add_link_options(-fsanitize=address,undefined)
endif()

find_package(Eigen3 REQUIRED NO_MODULE)
find_package(OpenCV REQUIRED COMPONENTS core imgproc imgcodecs)
find_package(nlohmann_json 3.10 REQUIRED)
find_package(CURL REQUIRED)
find_package(ZLIB REQUIRED)
find_package(Threads REQUIRED)
find_package(PkgConfig REQUIRED)
# Debian builds cpp-httplib as a library with OpenSSL/zlib/brotli enabled; its
# pkg-config file carries the matching defines so our class layout agrees.
pkg_check_modules(HTTPLIB REQUIRED IMPORTED_TARGET cpp-httplib)
pkg_check_modules(HIREDIS REQUIRED IMPORTED_TARGET hiredis)
if(BUILD_TESTING)
  find_package(GTest REQUIRED)
  find_package(benchmark QUIET)
endif()

# Where the bundled sample scene lives; the server loads it when --scenes is absent.
set(GRAFT_SAMPLE_DIR "${CMAKE_SOURCE_DIR}/data/sample" CACHE PATH "bundled sample scenes")
set(GRAFT_SHARED_DIR "${CMAKE_SOURCE_DIR}/../shared" CACHE PATH "shared public data (optional)")

add_subdirectory(core)
add_subdirectory(clients)
if(EXISTS "${CMAKE_SOURCE_DIR}/server/CMakeLists.txt")
  add_subdirectory(server)
endif()
if(NOT BUILD_TESTING)
  # The mock model server is a program of its own (the compose stack runs it).
  add_subdirectory(tests/mock_model)
elseif(GRAFT_FUZZ)
  enable_testing()
  # Only what the fuzz targets need: the unit tests and benchmarks stay in the g++ build.
  add_subdirectory(tests/fuzz)
else()
  enable_testing()
  add_subdirectory(tests)
  if(benchmark_FOUND)
    add_subdirectory(bench)
  endif()
endif()

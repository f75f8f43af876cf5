cmake_minimum_required(VERSION 3.18)
project(graft_server VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
add_compile_options(-Wall -Wextra)

find_package(Eigen3 REQUIRED NO_MODULE)
find_package(OpenCV REQUIRED COMPONENTS core imgproc imgcodecs)
find_package(nlohmann_json 3.10 REQUIRED)
find_package(CURL REQUIRED)
find_package(Threads REQUIRED)
find_package(PkgConfig REQUIRED)
# Debian builds cpp-httplib as a library with OpenSSL/zlib/brotli enabled; its
# pkg-config file carries the matching defines so our class layout agrees.
pkg_check_modules(HTTPLIB REQUIRED IMPORTED_TARGET cpp-httplib)
find_package(GTest REQUIRED)
find_package(benchmark QUIET)

# Where the bundled sample scene lives; the server loads it when --scenes is absent.
set(GRAFT_SAMPLE_DIR "${CMAKE_SOURCE_DIR}/data/sample" CACHE PATH "bundled sample scenes")
set(GRAFT_SHARED_DIR "${CMAKE_SOURCE_DIR}/../shared" CACHE PATH "shared public data (optional)")

enable_testing()
add_subdirectory(core)
add_subdirectory(clients)
if(EXISTS "${CMAKE_SOURCE_DIR}/server/CMakeLists.txt")
  add_subdirectory(server)
endif()
add_subdirectory(tests)
if(benchmark_FOUND)
  add_subdirectory(bench)
endif()

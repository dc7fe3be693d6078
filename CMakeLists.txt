cmake_minimum_required(VERSION 3.25)
project(granlab VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE RelWithDebInfo CACHE STRING "Build type" FORCE)
endif()

# OFF: the kernels' scalar/avx2/avx512 copies, chosen at run time, run as fast as -march=native
# (docs/PERFORMANCE.md, "The package build against the native one"), and on any x86-64.
option(GRANLAB_NATIVE "Compile everything for this machine's CPU (-march=native)" OFF)
option(GRANLAB_BUILD_TESTS "Build the GoogleTest suite" ON)
option(GRANLAB_BUILD_BENCH "Build the benchmarks" ON)

include(cmake/granlab_warnings.cmake)
include(cmake/granlab_sanitizers.cmake)
include(cmake/granlab_unity.cmake)
include(cmake/granlab_include_root.cmake)

if(GRANLAB_FUZZ)
  # The fuzzers need common/ (the scene, and the engine for feasibility) and granlabd's
  # libraries (the HTTP fuzzer): no executables, client, tests or benchmarks.
  find_package(Boost 1.74 REQUIRED)  # common/'s analysis uses Boost.Math; the server, Beast
  find_package(nlohmann_json 3.11 REQUIRED)
  find_package(Eigen3 3.4 REQUIRED NO_MODULE)
  find_package(Threads REQUIRED)
  add_subdirectory(common)
  add_subdirectory(server)
  add_subdirectory(tests/fuzz)
  return()
endif()

find_package(Boost 1.74 REQUIRED)
find_package(nlohmann_json 3.11 REQUIRED)
find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(CLI11 REQUIRED)
find_package(Threads REQUIRED)

add_subdirectory(common)
add_subdirectory(server)
add_subdirectory(client)
include(cmake/granlab_package.cmake)

if(GRANLAB_BUILD_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)
  add_subdirectory(tests)
endif()
if(GRANLAB_BUILD_BENCH)
  find_package(benchmark REQUIRED)
  add_subdirectory(bench)
endif()

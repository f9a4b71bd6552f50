cmake_minimum_required(VERSION 3.25)
project(dvm VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(DVM_SANITIZE "Build with address and undefined-behaviour sanitizers" OFF)
option(DVM_BUILD_TESTS "Build the tests" ON)
option(DVM_BUILD_BENCH "Build the benchmarks" ON)

# Every executable lands in one folder: the `dvm` dispatcher finds its `dvm-<command>`
# programs beside itself.
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)

include(cmake/DvmWarnings.cmake)

find_package(PkgConfig REQUIRED)
find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(nlohmann_json 3.11 REQUIRED)
find_package(CLI11 REQUIRED)

add_subdirectory(src)
add_subdirectory(apps/dvm)

if(DVM_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(DVM_BUILD_BENCH)
  add_subdirectory(bench)
endif()

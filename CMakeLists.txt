cmake_minimum_required(VERSION 3.18)
project(adaseg VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(ADASEG_BUILD_TESTS "Build the GoogleTest suite" ON)
option(ADASEG_BUILD_CLI "Build the adaseg command line" ON)
option(ADASEG_WITH_CERES "Build the Ceres reference solver for Eq. 8" ON)
option(ADASEG_BUILD_PCL_BENCHMARK "Build the PCL region-growing comparison (needs libpcl-dev)" OFF)

find_program(CCACHE_PROGRAM ccache)
if(CCACHE_PROGRAM)
  set(CMAKE_CXX_COMPILER_LAUNCHER "${CCACHE_PROGRAM}")
endif()

add_subdirectory(core)

if(ADASEG_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()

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

option(ADASEG_BUILD_BENCHMARK "Build the benchmark executables of core/bench" ON)
option(ADASEG_BUILD_PYTHON "Build the Python extensions adaseg._core and adaseg._io (pip install . sets it)" OFF)

add_subdirectory(core)

# Without the benchmark (the Python build), every executable of core/ but the command line
# (which has its own option) is left out of the default build.
if(NOT ADASEG_BUILD_BENCHMARK)
  get_property(ADASEG_CORE_TARGETS DIRECTORY core PROPERTY BUILDSYSTEM_TARGETS)
  foreach(target IN LISTS ADASEG_CORE_TARGETS)
    get_target_property(type ${target} TYPE)
    if(type STREQUAL "EXECUTABLE" AND NOT target STREQUAL "adaseg_cli")
      set_target_properties(${target} PROPERTIES EXCLUDE_FROM_ALL TRUE)
    endif()
  endforeach()
endif()

if(ADASEG_BUILD_PYTHON)
  add_subdirectory(python)
endif()

if(ADASEG_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()

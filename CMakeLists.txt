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
# AddressSanitizer + UndefinedBehaviorSanitizer over everything built here (scripts/test-sanitizers).
option(ADASEG_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
if(ADASEG_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()
# libFuzzer targets (tests/fuzz/, scripts/fuzz): clang only. Everything built here gets the
# fuzzer's coverage instrumentation and the same two sanitizers; the targets link libFuzzer.
option(ADASEG_BUILD_FUZZERS "Build the libFuzzer targets of tests/fuzz (clang)" OFF)
if(ADASEG_BUILD_FUZZERS)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "ADASEG_BUILD_FUZZERS needs clang (CXX=clang++-14; apt-get install clang-14 "
                        "libclang-rt-14-dev libomp-14-dev), not ${CMAKE_CXX_COMPILER_ID}")
  endif()
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-omit-frame-pointer
                      -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()
# The MeshLab filter (plugin_meshlab/): ON, OFF, or AUTO (ON when Debian's MeshLab source tree,
# fetched by scripts/fetch-meshlab-source, and the installed libmeshlab-common.so are both there).
set(ADASEG_BUILD_MESHLAB AUTO CACHE STRING "Build the MeshLab 2020.09 filter plugin: ON, OFF or AUTO")
set_property(CACHE ADASEG_BUILD_MESHLAB PROPERTY STRINGS AUTO ON OFF)
if(DEFINED ENV{XDG_CACHE_HOME})
  set(adaseg_cache_home "$ENV{XDG_CACHE_HOME}")
else()
  set(adaseg_cache_home "$ENV{HOME}/.cache")
endif()
set(ADASEG_MESHLAB_SOURCE_DIR "${adaseg_cache_home}/adaseg/meshlab-src" CACHE PATH
    "Debian's MeshLab 2020.09 source tree (scripts/fetch-meshlab-source)")
set(ADASEG_MESHLAB_LIB_DIR "/usr/lib/x86_64-linux-gnu/meshlab" CACHE PATH
    "The installed MeshLab's library folder (libmeshlab-common.so, plugins/)")
set(ADASEG_MESHLAB_COMMON_LIB "${ADASEG_MESHLAB_LIB_DIR}/libmeshlab-common.so")
set(ADASEG_MESHLAB_REASON "")
if(NOT EXISTS "${ADASEG_MESHLAB_SOURCE_DIR}/src/common/interfaces.h")
  set(ADASEG_MESHLAB_REASON "no MeshLab source tree at ${ADASEG_MESHLAB_SOURCE_DIR} (run scripts/fetch-meshlab-source or scripts/install-deps --meshlab)")
elseif(NOT EXISTS "${ADASEG_MESHLAB_COMMON_LIB}")
  set(ADASEG_MESHLAB_REASON "MeshLab is not installed (no ${ADASEG_MESHLAB_COMMON_LIB}; apt-get install meshlab)")
else()
  # MeshLab's common headers include Qt's, GLEW's and GLU's.
  find_package(Qt5 5.11 QUIET COMPONENTS Core Gui Widgets OpenGL Xml)
  find_path(ADASEG_GLEW_INCLUDE_DIR GL/glew.h)
  find_path(ADASEG_GLU_INCLUDE_DIR GL/glu.h)
  if(NOT Qt5_FOUND)
    set(ADASEG_MESHLAB_REASON "Qt 5 development files missing (apt-get install qtbase5-dev libqt5opengl5-dev)")
  elseif(NOT ADASEG_GLEW_INCLUDE_DIR OR NOT ADASEG_GLU_INCLUDE_DIR)
    set(ADASEG_MESHLAB_REASON "GLEW or GLU headers missing (apt-get install libglew-dev libglu1-mesa-dev)")
  endif()
endif()
if(ADASEG_BUILD_MESHLAB STREQUAL "AUTO")
  if(ADASEG_MESHLAB_REASON STREQUAL "")
    set(ADASEG_WITH_MESHLAB ON)
  else()
    set(ADASEG_WITH_MESHLAB OFF)
  endif()
elseif(ADASEG_BUILD_MESHLAB)
  if(NOT ADASEG_MESHLAB_REASON STREQUAL "")
    message(FATAL_ERROR "ADASEG_BUILD_MESHLAB=ON but ${ADASEG_MESHLAB_REASON}")
  endif()
  set(ADASEG_WITH_MESHLAB ON)
else()
  set(ADASEG_WITH_MESHLAB OFF)
  set(ADASEG_MESHLAB_REASON "the MeshLab plugin is not configured (ADASEG_BUILD_MESHLAB=OFF)")
endif()
if(ADASEG_WITH_MESHLAB)
  message(STATUS "adaseg: building the MeshLab plugin against ${ADASEG_MESHLAB_SOURCE_DIR}")
else()
  message(STATUS "adaseg: not building the MeshLab plugin: ${ADASEG_MESHLAB_REASON}")
endif()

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

if(ADASEG_WITH_MESHLAB)
  add_subdirectory(plugin_meshlab)
endif()

if(ADASEG_BUILD_PYTHON)
  add_subdirectory(python)
endif()

if(ADASEG_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
# The fuzz targets: libFuzzer binaries with ADASEG_BUILD_FUZZERS, else CTest replays of their
# saved inputs.
if(ADASEG_BUILD_TESTS OR ADASEG_BUILD_FUZZERS)
  add_subdirectory(tests/fuzz)
endif()

find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(OpenMP REQUIRED COMPONENTS CXX)
find_package(OpenMesh REQUIRED)
find_path(NANOFLANN_INCLUDE_DIR nanoflann.hpp REQUIRED)

set(ADASEG_CORE_SOURCES
  src/point_cloud.cpp
  src/colours.cpp
  src/progress.cpp
  src/neighbours.cpp
  src/scale.cpp
  src/moments.cpp
  src/density.cpp
  src/diversity.cpp
  src/normals.cpp
  src/curvature.cpp
  src/connectivity.cpp
  src/region_growing.cpp
  src/segment.cpp
  src/metrics.cpp
  src/mesh_metrics.cpp
  src/baselines/region_growing_rabbani.cpp
  src/baselines/density_peaks.cpp
  src/synthetic.cpp
  src/io/read_point_cloud.cpp
  src/io/ply.cpp
  src/io/pcd.cpp
  src/io/xyz.cpp
  src/io/seg.cpp
  src/io/mesh.cpp
  src/io/atomic_file.cpp
  src/io/decision_graph.cpp
)
if(ADASEG_WITH_CERES)
  find_package(Ceres 2.0 REQUIRED)
  list(APPEND ADASEG_CORE_SOURCES src/normals_ceres.cpp)
else()
  list(APPEND ADASEG_CORE_SOURCES src/normals_no_ceres.cpp)
endif()
add_library(adaseg ${ADASEG_CORE_SOURCES})
add_library(adaseg::adaseg ALIAS adaseg)
target_include_directories(adaseg
  PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  PRIVATE ${NANOFLANN_INCLUDE_DIR})
target_link_libraries(adaseg PUBLIC Eigen3::Eigen OpenMP::OpenMP_CXX PRIVATE OpenMeshCore)
if(ADASEG_WITH_CERES)
  target_link_libraries(adaseg PRIVATE Ceres::ceres)
endif()
target_compile_options(adaseg PRIVATE -Wall -Wextra)
# The reweighted fits and the density kernel spend their time in exp(): let the compiler use
# glibc's vector exp there. These files see finite points only (non-finite ones are dropped
# before any stage), so fast-math's assumptions hold.
set_source_files_properties(src/normals.cpp src/density.cpp PROPERTIES COMPILE_OPTIONS "-O3;-ffast-math")
# Fuzzing: comparison tracing leads the readers through keywords and counts, but in the numeric
# stages it slows every Eigen loop for no new paths (fuzz_segment ran 3 times as many inputs
# without it, in the same time).
if(ADASEG_BUILD_FUZZERS)
  set(adaseg_numeric_sources ${ADASEG_CORE_SOURCES})
  list(FILTER adaseg_numeric_sources EXCLUDE REGEX "^src/io/")
  set_property(SOURCE ${adaseg_numeric_sources} APPEND PROPERTY COMPILE_OPTIONS -fno-sanitize-coverage=trace-cmp)
endif()

if(ADASEG_BUILD_CLI)
  add_executable(adaseg_cli cli/main.cpp)
  set_target_properties(adaseg_cli PROPERTIES OUTPUT_NAME adaseg)
  target_link_libraries(adaseg_cli PRIVATE adaseg)
  install(TARGETS adaseg_cli RUNTIME DESTINATION bin)
endif()

add_executable(adaseg_benchmark bench/benchmark.cpp)
target_link_libraries(adaseg_benchmark PRIVATE adaseg)
target_include_directories(adaseg_benchmark PRIVATE ${NANOFLANN_INCLUDE_DIR})

add_executable(adaseg_sweep bench/sweep.cpp)
target_link_libraries(adaseg_sweep PRIVATE adaseg)

# PCL's region growing timed on the same clouds: a benchmark-only comparison (scripts/benchmark
# turns it on), never needed to build or test.
if(ADASEG_BUILD_PCL_BENCHMARK)
  # Debian's PCL config pulls in VTK, whose targets name MPI::MPI_C: find MPI first.
  enable_language(C)
  find_package(MPI QUIET COMPONENTS C)
  find_package(PCL 1.10 QUIET COMPONENTS common search features segmentation)
endif()
if(ADASEG_BUILD_PCL_BENCHMARK AND PCL_FOUND)
  add_executable(adaseg_pcl_benchmark bench/pcl_region_growing.cpp)
  target_include_directories(adaseg_pcl_benchmark PRIVATE ${PCL_INCLUDE_DIRS})
  target_link_libraries(adaseg_pcl_benchmark PRIVATE adaseg ${PCL_LIBRARIES})
  # Our Rabbani region growing against pcl::RegionGrowing on the same normals.
  add_executable(adaseg_pcl_rabbani_check bench/pcl_rabbani_check.cpp)
  target_include_directories(adaseg_pcl_rabbani_check PRIVATE ${PCL_INCLUDE_DIRS})
  target_link_libraries(adaseg_pcl_rabbani_check PRIVATE adaseg ${PCL_LIBRARIES})
  message(STATUS "PCL ${PCL_VERSION} found: building adaseg_pcl_benchmark and adaseg_pcl_rabbani_check")
elseif(ADASEG_BUILD_PCL_BENCHMARK)
  message(STATUS "PCL not found: adaseg_pcl_benchmark (benchmark-only comparison) not built")
endif()

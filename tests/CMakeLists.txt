find_package(GTest REQUIRED)
include(GoogleTest)

# One executable per test file, each discovered by CTest. Tests that need the shared data
# find it through ADASEG_DATA_DIR and fail, saying so, when it is missing.
get_filename_component(ADASEG_DATA_DIR "${PROJECT_SOURCE_DIR}/../shared/data" ABSOLUTE)
function(adaseg_add_test name)
  add_executable(${name} ${name}.cpp ${ARGN})
  target_link_libraries(${name} PRIVATE adaseg GTest::gmock GTest::gtest_main)
  target_include_directories(${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  target_compile_definitions(${name} PRIVATE
    ADASEG_DATA_DIR="${ADASEG_DATA_DIR}"
    ADASEG_TEST_TMP="${CMAKE_CURRENT_BINARY_DIR}/tmp")
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60)
endfunction()

# I/O
adaseg_add_test(test_io)
adaseg_add_test(test_decision_graph)

# Algorithm stages
adaseg_add_test(test_scale)
adaseg_add_test(test_neighbours)
adaseg_add_test(test_density_diversity)
adaseg_add_test(test_normals)
adaseg_add_test(test_curvature)
adaseg_add_test(test_region_growing)
adaseg_add_test(test_metrics)
adaseg_add_test(test_benchmark_metrics)
adaseg_add_test(test_baselines)
adaseg_add_test(test_mesh_metrics)
adaseg_add_test(test_segment)

# The command line, run as a user runs it
if(ADASEG_BUILD_CLI)
  adaseg_add_test(test_cli)
  target_compile_definitions(test_cli PRIVATE ADASEG_CLI="$<TARGET_FILE:adaseg_cli>")
  add_dependencies(test_cli adaseg_cli)
endif()

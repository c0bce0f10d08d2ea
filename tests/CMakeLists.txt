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

# The MeshLab filter in the real meshlabserver and meshlab (tests/meshlab/). Registered
# whether or not the plugin is built: without it every test reports itself skipped, with the reason.
if(ADASEG_WITH_MESHLAB)
  set(adaseg_meshlab_plugin "$<TARGET_FILE:filter_adaseg>")
else()
  set(adaseg_meshlab_plugin "")
endif()
# The headless tests compare with the command line, so they come with it.
if(ADASEG_BUILD_CLI)
  # They share one lock: several xvfb-run -a at once can race for a display number.
  add_executable(test_meshlab test_meshlab.cpp)
  target_link_libraries(test_meshlab PRIVATE adaseg GTest::gmock GTest::gtest_main)
  target_compile_definitions(test_meshlab PRIVATE
    ADASEG_DATA_DIR="${ADASEG_DATA_DIR}"
    ADASEG_TEST_TMP="${CMAKE_CURRENT_BINARY_DIR}/tmp")
  gtest_discover_tests(test_meshlab DISCOVERY_TIMEOUT 60 PROPERTIES RESOURCE_LOCK meshlab_xvfb TIMEOUT 600)
  target_compile_definitions(test_meshlab PRIVATE
    ADASEG_MESHLAB_PLUGIN="${adaseg_meshlab_plugin}"
    ADASEG_MESHLAB_SKIP_REASON="${ADASEG_MESHLAB_REASON}"
    ADASEG_MESHLAB_TOOLS="${CMAKE_CURRENT_SOURCE_DIR}/meshlab"
    ADASEG_SAMPLE_DIR="${PROJECT_SOURCE_DIR}/samples"
    ADASEG_MESHLAB_EXAMPLE_MLX="${PROJECT_SOURCE_DIR}/plugin_meshlab/self_adaptive_segmentation.mlx"
    ADASEG_CLI="$<TARGET_FILE:adaseg_cli>")
  add_dependencies(test_meshlab adaseg_cli)
  if(ADASEG_WITH_MESHLAB)
    add_dependencies(test_meshlab filter_adaseg)
  endif()
endif()

# The GUI: opens Filters > Segmentation in meshlab under Xvfb with xdotool and keeps a
# screenshot in build/artifacts/meshlab_filters_menu.png, applies the filter from its dialog
# (build/artifacts/meshlab_segmented.png). Exit code 77: skipped (reason printed).
add_test(NAME meshlab_gui_filters_menu
  COMMAND "${CMAKE_CURRENT_SOURCE_DIR}/meshlab/gui-test"
          "${CMAKE_CURRENT_BINARY_DIR}/tmp/meshlab-gui" "${adaseg_meshlab_plugin}"
          "${PROJECT_BINARY_DIR}/artifacts/meshlab_filters_menu.png" "${ADASEG_MESHLAB_REASON}"
          "${PROJECT_SOURCE_DIR}/samples/primitives.ply")
set_tests_properties(meshlab_gui_filters_menu PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 180
                     RESOURCE_LOCK meshlab_xvfb)

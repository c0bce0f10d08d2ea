# The MeshLab filter plugin (libfilter_adaseg.so) for Debian 12's MeshLab 2020.09, built
# against the headers of Debian's own source package (scripts/fetch-meshlab-source) and the
# installed libmeshlab-common.so. Configured by ADASEG_BUILD_MESHLAB in the top CMakeLists.txt.
find_package(Qt5 5.11 REQUIRED COMPONENTS Core Gui Widgets OpenGL Xml)

set(ADASEG_MESHLAB_PLUGIN_DIR "${ADASEG_MESHLAB_LIB_DIR}/plugins" CACHE PATH
    "Where cmake --install puts the MeshLab plugin (MeshLab's own plugin folder)")

add_library(meshlab_common SHARED IMPORTED)
set_target_properties(meshlab_common PROPERTIES
  IMPORTED_LOCATION "${ADASEG_MESHLAB_COMMON_LIB}"
  IMPORTED_NO_SONAME TRUE)

add_library(filter_adaseg MODULE filter_adaseg.cpp filter_adaseg.h)
set_target_properties(filter_adaseg PROPERTIES
  AUTOMOC ON
  PREFIX "lib"
  CXX_VISIBILITY_PRESET hidden
  VISIBILITY_INLINES_HIDDEN ON)
target_include_directories(filter_adaseg SYSTEM PRIVATE
  "${ADASEG_MESHLAB_SOURCE_DIR}/src"
  "${ADASEG_MESHLAB_SOURCE_DIR}/vcglib")
# MeshLab 2020.09 is built with float scalars; the plugin must agree.
target_compile_definitions(filter_adaseg PRIVATE MESHLAB_SCALAR=float)
target_link_libraries(filter_adaseg PRIVATE
  adaseg meshlab_common Qt5::Core Qt5::Gui Qt5::Widgets Qt5::OpenGL Qt5::Xml)
target_link_options(filter_adaseg PRIVATE -Wl,--no-undefined)
install(TARGETS filter_adaseg LIBRARY DESTINATION "${ADASEG_MESHLAB_PLUGIN_DIR}" COMPONENT meshlab)
install(FILES self_adaptive_segmentation.mlx DESTINATION share/adaseg COMPONENT meshlab)

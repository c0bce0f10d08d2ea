# The Python extension: adaseg._core (segmentation, metrics, colours, synthetic scenes) and
# adaseg._io (reading and writing files through the core's readers and writers), both over the
# static core library. Built by `pip install .` (scikit-build-core, see pyproject.toml) or
# with -DADASEG_BUILD_PYTHON=ON.
find_package(Python 3.9 REQUIRED COMPONENTS Interpreter Development.Module)
find_package(pybind11 2.10 CONFIG REQUIRED)
message(STATUS "adaseg: pybind11 ${pybind11_VERSION} from ${pybind11_DIR}")

pybind11_add_module(_core MODULE src/bindings.cpp)
target_link_libraries(_core PRIVATE adaseg)
target_compile_definitions(_core PRIVATE ADASEG_VERSION="${PROJECT_VERSION}")
target_compile_options(_core PRIVATE -Wall -Wextra)

# The I/O is a module of its own so that adaseg._core imports whatever the state of the
# file readers (an extension with an unresolved symbol cannot be imported at all).
pybind11_add_module(_io MODULE src/bindings_io.cpp)
target_link_libraries(_io PRIVATE adaseg)
target_compile_options(_io PRIVATE -Wall -Wextra)

if(SKBUILD)
  install(TARGETS _core _io LIBRARY DESTINATION adaseg COMPONENT python)
else()
  # A plain CMake build: the modules land beside a copy of the package, so that
  # PYTHONPATH=<build>/python works without installing.
  set_target_properties(_core _io PROPERTIES LIBRARY_OUTPUT_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR}/adaseg)
  file(GLOB ADASEG_PY_FILES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/adaseg/*)
  foreach(file ${ADASEG_PY_FILES})
    get_filename_component(name ${file} NAME)
    if(NOT name STREQUAL "__pycache__")
      configure_file(${file} ${CMAKE_CURRENT_BINARY_DIR}/adaseg/${name} COPYONLY)
    endif()
  endforeach()
endif()

# One fuzz target per reader (PLY, PCD, XYZ/TXT, .seg; OFF/OBJ/STL as "mesh") and one for
# segment on small clouds.
#
# With ADASEG_BUILD_FUZZERS (clang; scripts/fuzz) they are libFuzzer binaries, built with
# AddressSanitizer and UndefinedBehaviorSanitizer like the library under them. Otherwise each
# is linked with replay_main.cpp and CTest runs it over the seed corpus (seeds/<target>/, made
# from valid files by make-seeds) and every input that once crashed it (regressions/<target>/).
set(adaseg_fuzz_targets ply pcd xyz seg mesh segment)

foreach(target IN LISTS adaseg_fuzz_targets)
  if(target STREQUAL "segment")
    set(source fuzz_segment.cpp)
  else()
    set(source fuzz_read.cpp)
  endif()
  if(ADASEG_BUILD_FUZZERS)
    add_executable(fuzz_${target} ${source})
    target_link_options(fuzz_${target} PRIVATE -fsanitize=fuzzer)
  else()
    add_executable(fuzz_${target} ${source} replay_main.cpp)
    set(inputs ${CMAKE_CURRENT_SOURCE_DIR}/seeds/${target})
    if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/regressions/${target})
      list(APPEND inputs ${CMAKE_CURRENT_SOURCE_DIR}/regressions/${target})
    endif()
    add_test(NAME fuzz_replay.${target} COMMAND fuzz_${target} ${inputs})
  endif()
  if(target STREQUAL "mesh")
    target_compile_definitions(fuzz_${target} PRIVATE ADASEG_FUZZ_MESH)
  elseif(NOT target STREQUAL "segment")
    target_compile_definitions(fuzz_${target} PRIVATE ADASEG_FUZZ_PARSE=parse_${target})
  endif()
  target_link_libraries(fuzz_${target} PRIVATE adaseg)
endforeach()

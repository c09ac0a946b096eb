# Fuzz targets. With -DSPHEREMORPH_FUZZ=ON and clang they are libFuzzer binaries (fuzz_<name>);
# otherwise they are built with a replay main() and ctest replays each target's inputs through
# them: its seed corpus (fuzz/corpus/<name>; the readers' and repairs' seeds are the test corpus
# of mesh files) and the minimised inputs of past findings (fuzz/regressions/<name>).
#   read        any bytes through every reader, validation and the lossless fixes
#   repair      validation and every opt-in repair, held to what they promise
#   predicates  the exact predicates against their exact-only forms and their symmetries
#   pipeline    generated genus-0 meshes through maps, overlay, interpolation and export
set(SPHEREMORPH_FUZZ_TARGETS read repair predicates pipeline)
foreach(t ${SPHEREMORPH_FUZZ_TARGETS})
  if(SPHEREMORPH_FUZZ)
    add_executable(fuzz_${t} fuzz_${t}.cpp)
    target_compile_options(fuzz_${t} PRIVATE -fsanitize=fuzzer)
    target_link_options(fuzz_${t} PRIVATE -fsanitize=fuzzer)
  else()
    add_executable(fuzz_${t} fuzz_${t}.cpp replay_main.cpp)
    set(replay_dirs)
    if(t STREQUAL "read" OR t STREQUAL "repair")
      list(APPEND replay_dirs ${PROJECT_SOURCE_DIR}/tests/corpus)
    endif()
    foreach(d ${PROJECT_SOURCE_DIR}/fuzz/corpus/${t} ${PROJECT_SOURCE_DIR}/fuzz/regressions/${t})
      if(EXISTS ${d})
        list(APPEND replay_dirs ${d})
      endif()
    endforeach()
    if(t STREQUAL "read" AND EXISTS /usr/share/assimp/models)
      list(APPEND replay_dirs /usr/share/assimp/models)
    endif()
    add_test(NAME fuzz_${t}_replay COMMAND fuzz_${t} ${replay_dirs})
    set_tests_properties(fuzz_${t}_replay PROPERTIES TIMEOUT 900)
  endif()
  target_include_directories(fuzz_${t} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  target_link_libraries(fuzz_${t} PRIVATE spheremorph)
endforeach()

# One program per table family; each reads ../shared/meshes (SPHEREMORPH_SHARED_DIR) and may use
# the library's private headers (src/).
foreach(bench io prepare sphere_map overlay equiareal correspondence interpolation render morph)
  add_executable(bench_${bench} ${bench}.cpp)
  target_link_libraries(bench_${bench} PRIVATE spheremorph)
  target_include_directories(bench_${bench} PRIVATE ${PROJECT_SOURCE_DIR}/src)
  target_compile_definitions(bench_${bench} PRIVATE
    SPHEREMORPH_SHARED_DIR="${SPHEREMORPH_SHARED_DIR}")
endforeach()
# bench_morph times the command itself, a process a row.
target_compile_definitions(bench_morph PRIVATE SPHEREMORPH_CLI="$<TARGET_FILE:spheremorph_cli>")
add_dependencies(bench_morph spheremorph_cli)
# bench_prepare generates the tests' hostile shapes (tests/shapes.h), bench_correspondence their
# bent partners (tests/bent_partner.h).
target_include_directories(bench_prepare PRIVATE ${PROJECT_SOURCE_DIR}/tests)
target_include_directories(bench_correspondence PRIVATE ${PROJECT_SOURCE_DIR}/tests)

add_executable(bench_io io.cpp)
target_link_libraries(bench_io PRIVATE spheremorph)
target_include_directories(bench_io PRIVATE ${PROJECT_SOURCE_DIR}/src)

add_executable(bench_sphere_map sphere_map.cpp)
target_link_libraries(bench_sphere_map PRIVATE spheremorph)
target_include_directories(bench_sphere_map PRIVATE ${PROJECT_SOURCE_DIR}/src)
target_compile_definitions(bench_sphere_map PRIVATE
  SPHEREMORPH_SHARED_DIR="${SPHEREMORPH_SHARED_DIR}")

add_executable(bench_overlay overlay.cpp)
target_link_libraries(bench_overlay PRIVATE spheremorph)
target_include_directories(bench_overlay PRIVATE ${PROJECT_SOURCE_DIR}/src)
target_compile_definitions(bench_overlay PRIVATE
  SPHEREMORPH_SHARED_DIR="${SPHEREMORPH_SHARED_DIR}")

add_executable(bench_equiareal equiareal.cpp)
target_link_libraries(bench_equiareal PRIVATE spheremorph)
target_include_directories(bench_equiareal PRIVATE ${PROJECT_SOURCE_DIR}/src)
target_compile_definitions(bench_equiareal PRIVATE
  SPHEREMORPH_SHARED_DIR="${SPHEREMORPH_SHARED_DIR}")

add_executable(bench_correspondence correspondence.cpp)
target_link_libraries(bench_correspondence PRIVATE spheremorph)
target_include_directories(bench_correspondence PRIVATE ${PROJECT_SOURCE_DIR}/src)
target_compile_definitions(bench_correspondence PRIVATE
  SPHEREMORPH_SHARED_DIR="${SPHEREMORPH_SHARED_DIR}")

add_executable(bench_render render.cpp)
target_link_libraries(bench_render PRIVATE spheremorph)
target_include_directories(bench_render PRIVATE ${PROJECT_SOURCE_DIR}/src)
target_compile_definitions(bench_render PRIVATE
  SPHEREMORPH_SHARED_DIR="${SPHEREMORPH_SHARED_DIR}")

add_executable(bench_interpolation interpolation.cpp)
target_link_libraries(bench_interpolation PRIVATE spheremorph)
target_include_directories(bench_interpolation PRIVATE ${PROJECT_SOURCE_DIR}/src)
target_compile_definitions(bench_interpolation PRIVATE
  SPHEREMORPH_SHARED_DIR="${SPHEREMORPH_SHARED_DIR}")

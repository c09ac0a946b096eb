add_executable(bench_io io.cpp)
target_link_libraries(bench_io PRIVATE spheremorph)
target_include_directories(bench_io PRIVATE ${PROJECT_SOURCE_DIR}/src)

cmake_minimum_required(VERSION 3.25)
project(spheremorph VERSION 0.1.0 LANGUAGES CXX
        DESCRIPTION "Morph any closed genus-0 triangle mesh into any other")

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(SPHEREMORPH_BUILD_TESTS "Build the GoogleTest suite" ON)
option(SPHEREMORPH_BUILD_BENCH "Build the benchmark programs" ON)
option(SPHEREMORPH_SANITIZE "Build with -fsanitize=address,undefined" OFF)
option(SPHEREMORPH_FUZZ "Build the fuzz targets as libFuzzer binaries (needs clang)" OFF)
set(SPHEREMORPH_SHARED_DIR "${CMAKE_CURRENT_SOURCE_DIR}/../shared" CACHE PATH
    "The shared folder with test meshes (../shared beside the checkout)")

if(SPHEREMORPH_FUZZ)
  # libFuzzer with AddressSanitizer and UndefinedBehaviorSanitizer on the library too. Line tables
  # (after RelWithDebInfo's -g, so they win) are all a sanitizer's stack trace needs, and the
  # build is faster without the rest of the debug information.
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-sanitize-recover=all
                      -fno-omit-frame-pointer -gline-tables-only)
  add_link_options(-fsanitize=address,undefined)
endif()
if(SPHEREMORPH_SANITIZE)
  # -g1: line tables for the stack traces, as in the fuzz build.
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=all
                      -g1)
  add_link_options(-fsanitize=address,undefined)
endif()

find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(TinyGLTF REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(CLI11 REQUIRED)
find_package(OpenMP REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(GMP REQUIRED IMPORTED_TARGET gmp gmpxx)
find_package(Qhull REQUIRED)  # Qhull::qhull_r, the reentrant C library (convex hulls, features/)
find_package(nanoflann REQUIRED)  # nanoflann::nanoflann, header-only k-d trees (core/nearest)
# METIS (Apache-2.0, Debian libmetis-dev; no CMake or pkg-config file): the nested-dissection
# ordering of the large sparse factorisations (core/sparse_ldlt).
find_path(METIS_INCLUDE_DIR metis.h REQUIRED)
find_library(METIS_LIBRARY metis REQUIRED)
add_library(spheremorph_metis INTERFACE IMPORTED)
target_include_directories(spheremorph_metis SYSTEM INTERFACE ${METIS_INCLUDE_DIR})
target_link_libraries(spheremorph_metis INTERFACE ${METIS_LIBRARY})
# render/: off-screen OpenGL ES 3 through EGL (Mesa's llvmpipe without a GPU), PNG and GIF files.
pkg_check_modules(EGL REQUIRED IMPORTED_TARGET egl glesv2)
find_package(PNG REQUIRED)
find_package(GIF REQUIRED)

# One folder per stage of the pipeline (docs/architecture.md); each stage includes only the
# stages before it: core <- io <- prepare <- sphere <- features <- overlay <- morph <- report <- render
# (<- app).
set(SPHEREMORPH_STAGES core io prepare sphere features overlay morph report render)
set(SPHEREMORPH_SOURCES)
foreach(stage ${SPHEREMORPH_STAGES})
  file(GLOB stage_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/${stage}/*.cpp)
  list(APPEND SPHEREMORPH_SOURCES ${stage_sources})
endforeach()
add_library(spheremorph ${SPHEREMORPH_SOURCES})
add_library(spheremorph::spheremorph ALIAS spheremorph)
# The expansion arithmetic of the exact predicates needs every rounding where it is written.
set_source_files_properties(src/core/predicates.cpp PROPERTIES COMPILE_OPTIONS -ffp-contract=off)
target_include_directories(spheremorph PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:include>
  PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(spheremorph
  # Reports are nlohmann::ordered_json values (report/json.h), so the JSON headers are public.
  PUBLIC Eigen3::Eigen nlohmann_json::nlohmann_json
  PRIVATE TinyGLTF::TinyGLTF PkgConfig::GMP Qhull::qhull_r nanoflann::nanoflann spheremorph_metis
          OpenMP::OpenMP_CXX
          PkgConfig::EGL PNG::PNG GIF::GIF)
target_compile_options(spheremorph PRIVATE -Wall -Wextra)
target_compile_definitions(spheremorph PRIVATE SPHEREMORPH_VERSION="${PROJECT_VERSION}")

add_executable(spheremorph_cli app/main.cpp app/check.cpp app/repair.cpp app/convert.cpp app/describe.cpp app/input_output.cpp app/map.cpp app/features.cpp app/landmarks.cpp app/morph.cpp app/http_server.cpp app/view.cpp app/render.cpp app/resources.cpp app/stages.cpp app/timeout.cpp app/wait_policy.cpp)
target_include_directories(spheremorph_cli PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/app)
set_target_properties(spheremorph_cli PROPERTIES OUTPUT_NAME spheremorph)
target_link_libraries(spheremorph_cli PRIVATE spheremorph CLI11::CLI11 nlohmann_json::nlohmann_json
  OpenMP::OpenMP_CXX)
target_compile_options(spheremorph_cli PRIVATE -Wall -Wextra)
target_compile_definitions(spheremorph_cli PRIVATE SPHEREMORPH_VERSION="${PROJECT_VERSION}"
  # Where `spheremorph view` finds the viewer page (overridable at run time).
  SPHEREMORPH_VIEWER_DIR="${CMAKE_CURRENT_SOURCE_DIR}/viewer")

include(GNUInstallDirs)
install(TARGETS spheremorph spheremorph_cli)
install(DIRECTORY include/spheremorph DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})

if(SPHEREMORPH_BUILD_TESTS OR SPHEREMORPH_FUZZ)
  enable_testing()
endif()
if(SPHEREMORPH_BUILD_TESTS AND NOT SPHEREMORPH_FUZZ)
  add_subdirectory(tests)
endif()
if(SPHEREMORPH_BUILD_TESTS OR SPHEREMORPH_FUZZ)
  add_subdirectory(fuzz)
endif()
if(SPHEREMORPH_BUILD_BENCH)
  add_subdirectory(bench)
endif()

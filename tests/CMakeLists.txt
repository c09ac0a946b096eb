find_package(GTest REQUIRED)
include(GoogleTest)

# One executable per <concern>_test.cpp, so each builds and runs on its own.
file(GLOB SPHEREMORPH_TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_test.cpp)
foreach(src ${SPHEREMORPH_TEST_SOURCES})
  get_filename_component(name ${src} NAME_WE)
  add_executable(${name} ${src})
  target_link_libraries(${name} PRIVATE spheremorph GTest::gtest_main PkgConfig::GMP
    nlohmann_json::nlohmann_json)
  target_include_directories(${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR} ${PROJECT_SOURCE_DIR}/src)
  target_compile_definitions(${name} PRIVATE
    SPHEREMORPH_SHARED_DIR="${SPHEREMORPH_SHARED_DIR}"
    SPHEREMORPH_CORPUS_DIR="${CMAKE_CURRENT_SOURCE_DIR}/corpus"
    SPHEREMORPH_CLI="$<TARGET_FILE:spheremorph_cli>")
  # Tests over Debian's assimp-testmodels corpus exist only where that package is installed
  # (.ci/run installs it); elsewhere they are not built, rather than skipped.
  if(EXISTS /usr/share/assimp/models)
    target_compile_definitions(${name} PRIVATE SPHEREMORPH_ASSIMP_DIR="/usr/share/assimp/models")
  endif()
  add_dependencies(${name} spheremorph_cli)
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 600)
endforeach()

# The layout itself: stage folders, no stage including a later one, no include cycle.
find_package(Python3 REQUIRED COMPONENTS Interpreter)
add_test(NAME layering COMMAND Python3::Interpreter ${PROJECT_SOURCE_DIR}/scripts/check_layers.py
  ${PROJECT_SOURCE_DIR})

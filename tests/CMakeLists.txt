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
  # OpenMP threads sleep while they wait, as the command's do (app/wait_policy.cpp): ctest -j
  # runs tests side by side, and spinning threads would slow each other down several times over.
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60
    PROPERTIES TIMEOUT 600 ENVIRONMENT OMP_WAIT_POLICY=passive)
endforeach()

# The layout itself: stage folders, no stage including a later one, no include cycle.
find_package(Python3 REQUIRED COMPONENTS Interpreter)
add_test(NAME layering COMMAND Python3::Interpreter ${PROJECT_SOURCE_DIR}/scripts/check_layers.py
  ${PROJECT_SOURCE_DIR})

# The web viewer in a real browser (viewer/test/viewer.test.mjs): Debian's chromium, headless,
# driven by playwright-core, against `spheremorph view`. It skips (exit 77) only when chromium or
# viewer/node_modules is missing; scripts/install-deps.sh installs both. Not under the sanitizers:
# it tests the page, and chromium's start-up would dominate a sanitizer run.
find_program(SPHEREMORPH_NODE node)
if(NOT SPHEREMORPH_SANITIZE)
  if(SPHEREMORPH_NODE)
    set(viewer_test_command ${SPHEREMORPH_NODE} ${PROJECT_SOURCE_DIR}/viewer/test/viewer.test.mjs)
  else()
    set(viewer_test_command sh -c "echo 'node is not installed: run scripts/install-deps.sh'; exit 1")
  endif()
  add_test(NAME viewer_browser COMMAND ${viewer_test_command} $<TARGET_FILE:spheremorph_cli>
    ${CMAKE_CURRENT_BINARY_DIR}/viewer_browser ${SPHEREMORPH_SHARED_DIR}/meshes/spot_small.obj
    ${SPHEREMORPH_SHARED_DIR}/meshes/bunny_small.obj)
  set_tests_properties(viewer_browser PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 120)
endif()
# The viewer's time line (K morph targets in sequence) needs node only.
if(SPHEREMORPH_NODE)
  add_test(NAME viewer_player COMMAND ${SPHEREMORPH_NODE} ${PROJECT_SOURCE_DIR}/viewer/test/player.test.mjs)
endif()

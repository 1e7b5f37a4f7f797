find_package(Catch2 2.13 REQUIRED)
include(Catch)

# One Catch2 main for every test program (Catch2 v2's main is slow to compile: build it once).
add_library(quatvk_catch_main OBJECT catch_main.cpp)
target_link_libraries(quatvk_catch_main PUBLIC Catch2::Catch2)
quatvk_warnings(quatvk_catch_main)

# Shaders of the tests' own compute passes (what a host renderer runs beside quatvk's), as
# <quatvk_test_shaders.hpp>. They include quatvk's shaders/*.glsl like any other shader folder.
file(GLOB QUATVK_TEST_SHADERS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/shaders/*.comp)
quatvk_embed_shaders(quatvk_test_shaders SOURCES ${QUATVK_TEST_SHADERS})
quatvk_warnings(quatvk_test_shaders)

# One test program per part; tests mirror src/: tests/math ↔ src/math, tests/gpu ↔ src/gpu, ...
# The tests are white-box: src/'s internal headers are on their include path (not the library's).
function(quatvk_test_part name dir)
  file(GLOB srcs CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${dir}/*.cpp)
  if(NOT srcs)
    return()
  endif()
  add_executable(${name} ${srcs} $<TARGET_OBJECTS:quatvk_catch_main>)
  target_include_directories(${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR} ${PROJECT_SOURCE_DIR}/src)
  target_link_libraries(${name} PRIVATE Catch2::Catch2 ${ARGN})
  target_compile_definitions(${name} PRIVATE QUATVK_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  quatvk_warnings(${name})
  # Validation layer on for every test (the GPU tests fail on any message it reports).
  # The prefix lets ctest select a part: ctest -R '^test_gpu:'.
  catch_discover_tests(${name}
    TEST_PREFIX "${name}: "
    # (One variable only: catch_discover_tests splits property values at ';'.)
    PROPERTIES ENVIRONMENT "QUATVK_VALIDATION=1"
    # A test that cannot run here (no ../shared models, no Vulkan device) says so with a Catch2
    # WARN "skipped: …"; ctest then lists it as skipped instead of passed.
    SKIP_REGULAR_EXPRESSION "(skipped|SKIPPED): "
    TIMEOUT 300)
endfunction()

# The CPU library alone: that it builds, links and passes without Vulkan is checked here.
quatvk_test_part(test_math math quatvk_math)
quatvk_test_part(test_gpu gpu quatvk::quatvk quatvk_test_shaders)
if(TARGET test_gpu)
  # tests/gpu builds pipelines of quatvk's own shaders through "gpu/compute.hpp".
  target_include_directories(test_gpu PRIVATE $<TARGET_PROPERTY:quatvk_shaders,INTERFACE_INCLUDE_DIRECTORIES>)
endif()
quatvk_test_part(test_anim anim quatvk::quatvk quatvk_test_shaders)
quatvk_test_part(test_import import quatvk::quatvk quatvk_test_shaders nlohmann_json::nlohmann_json)
if(TARGET quatvk_cli)
  quatvk_test_part(test_tools tools quatvk::quatvk quatvk_test_shaders nlohmann_json::nlohmann_json)
  if(TARGET test_tools)
    target_compile_definitions(test_tools PRIVATE QUATVK_CLI_PATH="$<TARGET_FILE:quatvk_cli>")
    add_dependencies(test_tools quatvk_cli)
  endif()
else()
  message(STATUS "quatvk: QUATVK_BUILD_TOOLS is OFF: tests/tools (they run the quatvk program) are not built")
endif()

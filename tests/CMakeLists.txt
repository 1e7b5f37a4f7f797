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
# catch_discover_tests splits test names at ';' (a CMake list): such a case is registered under a
# piece of its name, runs as "No test cases matched" and passes without running. Refused here.
file(GLOB_RECURSE quatvk_test_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
foreach(source ${quatvk_test_sources})
  file(STRINGS ${source} semicolon_names REGEX "TEST_CASE\\(\"[^\"]*;")
  if(semicolon_names)
    message(FATAL_ERROR "${source}: a TEST_CASE name with ';' (ctest would not run it): use ',' instead")
  endif()
endforeach()

function(quatvk_test_part name dir)
  file(GLOB srcs CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${dir}/*.cpp)
  if(NOT srcs)
    return()
  endif()
  add_executable(${name} ${srcs} $<TARGET_OBJECTS:quatvk_catch_main> ${QUATVK_KEEP_LOADED})
  target_include_directories(${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR} ${PROJECT_SOURCE_DIR}/src ${PROJECT_SOURCE_DIR}/shaders)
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
# The tests make pipeline files from the shared models with gltfpack (Debian's gltfpack) at test
# time, and encode small meshopt streams of their own with libmeshoptimizer's encoders.
find_program(QUATVK_GLTFPACK gltfpack)
if(NOT QUATVK_GLTFPACK)
  set(QUATVK_GLTFPACK "")
  message(STATUS "quatvk: gltfpack not found: the tests on gltfpack's files will report themselves skipped")
endif()
quatvk_test_part(test_import import quatvk::quatvk quatvk_test_shaders nlohmann_json::nlohmann_json
  meshoptimizer::meshoptimizer)
if(TARGET test_import)
  target_compile_definitions(test_import PRIVATE QUATVK_GLTFPACK="${QUATVK_GLTFPACK}")
endif()
# The assimp importer (QUATVK_ASSIMP): white-box tests that build aiScenes of their own, and the
# real files of Debian's assimp-testmodels (skipped, with a message, where that package is absent)
# compared with `assimp export` (assimp-utils) followed by the glTF importer.
if(TARGET quatvk_assimp)
  find_path(QUATVK_ASSIMP_MODELS BVH/01_01.bvh PATHS /usr/share/assimp/models NO_DEFAULT_PATH)
  if(NOT QUATVK_ASSIMP_MODELS)
    set(QUATVK_ASSIMP_MODELS "")
    message(STATUS "quatvk: assimp-testmodels not found: the tests on its files will report themselves skipped")
  endif()
  find_program(QUATVK_ASSIMP_PROGRAM assimp)
  if(NOT QUATVK_ASSIMP_PROGRAM)
    set(QUATVK_ASSIMP_PROGRAM "")
    message(STATUS "quatvk: the assimp program (assimp-utils) not found: the glTF-route comparisons will report themselves skipped")
  endif()
  # assimp through quatvk::assimp only, so that libtinygltf comes first (see quatvk_assimp).
  quatvk_test_part(test_assimp import/assimp quatvk::assimp)
  if(TARGET test_assimp)
    target_compile_definitions(test_assimp PRIVATE QUATVK_ASSIMP_MODELS="${QUATVK_ASSIMP_MODELS}"
      QUATVK_ASSIMP_PROGRAM="${QUATVK_ASSIMP_PROGRAM}")
  endif()
endif()

# The CLI's model-file dispatch as a CLI built without assimp has it (src/tools/model_file.cpp
# without QUATVK_HAVE_ASSIMP): a non-glTF file is refused, naming the `assimp export` conversion.
add_executable(test_tools_without_assimp tools/without_assimp/test_model_file.cpp
  ${PROJECT_SOURCE_DIR}/src/tools/model_file.cpp $<TARGET_OBJECTS:quatvk_catch_main> ${QUATVK_KEEP_LOADED})
target_include_directories(test_tools_without_assimp PRIVATE ${CMAKE_CURRENT_SOURCE_DIR} ${PROJECT_SOURCE_DIR}/src)
target_link_libraries(test_tools_without_assimp PRIVATE Catch2::Catch2 quatvk::quatvk)
quatvk_warnings(test_tools_without_assimp)
catch_discover_tests(test_tools_without_assimp TEST_PREFIX "test_tools_without_assimp: " TIMEOUT 60)

if(TARGET quatvk_cli)
  quatvk_test_part(test_tools tools quatvk::quatvk quatvk_test_shaders nlohmann_json::nlohmann_json)
  if(TARGET test_tools)
    target_compile_definitions(test_tools PRIVATE QUATVK_CLI_PATH="$<TARGET_FILE:quatvk_cli>"
      QUATVK_GLTFPACK="${QUATVK_GLTFPACK}")
    add_dependencies(test_tools quatvk_cli)
    if(TARGET quatvk_assimp)  # the CLI reads FBX, BVH, ... (its tests and the docs' commands run)
      target_compile_definitions(test_tools PRIVATE QUATVK_TEST_HAVE_ASSIMP=1)
    endif()
    # tools/test_render_labels.cpp lays out the renderer's scenes in-process (labels, scenes and
    # models of src/render: no Vulkan of their own).
    target_sources(test_tools PRIVATE ${PROJECT_SOURCE_DIR}/src/render/labels.cpp
      ${PROJECT_SOURCE_DIR}/src/render/scenes.cpp ${PROJECT_SOURCE_DIR}/src/render/models.cpp)
    # stb_image reads back the PNG files `quatvk render` writes (and stb_easy_font, the labels' font).
    target_include_directories(test_tools PRIVATE ${QUATVK_STB_INCLUDE})
    target_link_libraries(test_tools PRIVATE ${QUATVK_STB_LIBRARY})
    # tools/test_cli_assimp.cpp runs the CLI on FBX, BVH, ... files: only where the CLI has the
    # importer (else its cases report themselves skipped), on assimp-testmodels where installed.
    if(TARGET quatvk_assimp)
      target_compile_definitions(test_tools PRIVATE QUATVK_TEST_HAVE_ASSIMP=1
        QUATVK_ASSIMP_MODELS="${QUATVK_ASSIMP_MODELS}" QUATVK_ASSIMP_PROGRAM="${QUATVK_ASSIMP_PROGRAM}")
    endif()
  endif()
else()
  message(STATUS "quatvk: QUATVK_BUILD_TOOLS is OFF: tests/tools (they run the quatvk program) are not built")
endif()

# --- A program outside quatvk built against it three ways (tests/consumer/run.sh): against the
# installed package with find_package, with add_subdirectory of this source tree, and with a
# plain compiler command line from `pkg-config --cflags --libs quatvk`. Each runs a GPU slerp
# batch checked against the CPU library, and again with --corrupt, which must fail.
if(QUATVK_INSTALL)
  find_package(PkgConfig QUIET)
  set(consumer_dir ${CMAKE_CURRENT_BINARY_DIR}/consumer)
  # name=value arguments, so an empty one (config without a build type) keeps its place.
  set(consumer_args
    source=${PROJECT_SOURCE_DIR} build=${PROJECT_BINARY_DIR} prefix=${consumer_dir}/prefix
    generator=${CMAKE_GENERATOR} cxx=${CMAKE_CXX_COMPILER} config=$<CONFIG>
    pkg_config=${PKG_CONFIG_EXECUTABLE})
  set(consumer_run bash ${CMAKE_CURRENT_SOURCE_DIR}/consumer/run.sh)
  add_test(NAME "consumer: install"
    COMMAND ${consumer_run} install ${consumer_args})
  set_tests_properties("consumer: install" PROPERTIES FIXTURES_SETUP quatvk_installed TIMEOUT 120)
  set(modes find_package add_subdirectory)
  if(PKG_CONFIG_FOUND)
    list(APPEND modes pkg-config)
  else()
    message(STATUS "quatvk: pkg-config not found: the test 'consumer: pkg-config' is not registered")
  endif()
  foreach(mode ${modes})
    add_test(NAME "consumer: ${mode}"
      COMMAND ${consumer_run} ${mode} work=${consumer_dir}/${mode} ${consumer_args})
    set_tests_properties("consumer: ${mode}" PROPERTIES
      ENVIRONMENT QUATVK_VALIDATION=1
      SKIP_REGULAR_EXPRESSION "skipped: "
      TIMEOUT 600)
    if(mode STREQUAL "add_subdirectory")
      # Builds quatvk itself (a minute): no installed tree needed, and started first under -j.
      set_tests_properties("consumer: ${mode}" PROPERTIES COST 1000)
    else()
      set_tests_properties("consumer: ${mode}" PROPERTIES FIXTURES_REQUIRED quatvk_installed)
    endif()
  endforeach()
endif()

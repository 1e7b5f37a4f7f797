cmake_minimum_required(VERSION 3.25)
project(quatvk VERSION 0.2.0
  DESCRIPTION "Rotation interpolation on the GPU with Vulkan compute shaders"
  LANGUAGES CXX)

# Every path below is relative to this project (PROJECT_*/CMAKE_CURRENT_*), never CMAKE_SOURCE_DIR:
# quatvk also builds inside another project through add_subdirectory.
set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
# As a sub-project the parent chooses the build type.
get_property(QUATVK_MULTI_CONFIG GLOBAL PROPERTY GENERATOR_IS_MULTI_CONFIG)
if(PROJECT_IS_TOP_LEVEL AND NOT QUATVK_MULTI_CONFIG AND NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(QUATVK_WERROR "Treat warnings as errors (CI)" OFF)
# Programs and tests by default only when quatvk is the project being built, not a dependency.
option(QUATVK_BUILD_TOOLS "Build the quatvk command-line tool" ${PROJECT_IS_TOP_LEVEL})
option(QUATVK_BUILD_TESTS "Build the test suite" ${PROJECT_IS_TOP_LEVEL})
option(QUATVK_BUILD_BENCH "Build the benchmarks" ${PROJECT_IS_TOP_LEVEL})
option(QUATVK_BUILD_EXAMPLES "Build the examples (examples/; with the tests, each is a test too)" ${PROJECT_IS_TOP_LEVEL})
# Install rules by default, as a sub-project too (meshoptimizer's rule: MESHOPT_INSTALL is ON):
# a parent that installs and exports a target linking quatvk::quatvk needs quatvk in an export
# set. A parent that ships nothing of quatvk sets QUATVK_INSTALL OFF before add_subdirectory.
option(QUATVK_INSTALL "Install the library, its headers, CMake package and quatvk.pc" ON)

include(GNUInstallDirs)

# Sanitizers for every target of this build (CI's second stage: address,undefined), top level
# only: a parent project chooses its own. Recovery off, so a report fails the test.
set(QUATVK_SANITIZE "" CACHE STRING "Sanitizers, e.g. address,undefined (top-level builds only)")
if(QUATVK_SANITIZE)
  if(NOT PROJECT_IS_TOP_LEVEL)
    message(WARNING "quatvk: QUATVK_SANITIZE is ignored in a sub-project build")
  else()
    add_compile_options(-fsanitize=${QUATVK_SANITIZE} -fno-sanitize-recover=all -fno-omit-frame-pointer)
    add_link_options(-fsanitize=${QUATVK_SANITIZE})
    if(QUATVK_SANITIZE MATCHES "address|leak")
      # Programs of a LeakSanitizer build never unload a shared object (why: the file's comment).
      add_library(quatvk_keep_loaded OBJECT tests/sanitizers/keep_loaded.cpp)
      set(QUATVK_KEEP_LOADED $<TARGET_OBJECTS:quatvk_keep_loaded>)
      add_link_options(-Wl,--export-dynamic-symbol=dlclose)
    endif()
  endif()
endif()
# libFuzzer harnesses (tests/fuzz): a clang build in which every target is instrumented.
option(QUATVK_FUZZ "Build the libFuzzer harnesses of tests/fuzz (clang; instruments every target)" OFF)
if(QUATVK_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "QUATVK_FUZZ needs clang (libFuzzer): configure with -DCMAKE_CXX_COMPILER=clang++")
  endif()
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-sanitize-recover=all -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined)
endif()

# Everything from Debian's packages, nothing vendored or downloaded.
find_package(glm REQUIRED)
find_package(Vulkan REQUIRED COMPONENTS glslangValidator)
find_package(TinyGLTF REQUIRED)
find_package(meshoptimizer REQUIRED)  # EXT_meshopt_compression decoding (libmeshoptimizer-dev)
find_package(nlohmann_json REQUIRED)
find_package(Threads REQUIRED)
find_program(SPIRV_VAL spirv-val REQUIRED)
if(QUATVK_BUILD_TOOLS)
  find_package(CLI11 REQUIRED)
endif()

include(${PROJECT_SOURCE_DIR}/cmake/EmbedShaders.cmake)

# Warnings on quatvk's own targets only, not on a parent project's.
function(quatvk_warnings target)
  target_compile_options(${target} PRIVATE -Wall -Wextra -Wpedantic $<$<BOOL:${QUATVK_WERROR}>:-Werror>)
endfunction()

# What code including <quatvk/...> needs, so a consumer compiles the headers as the library does.
function(quatvk_public_usage target)
  target_include_directories(${target} PUBLIC
    $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include>
    $<BUILD_INTERFACE:${PROJECT_BINARY_DIR}/include>  # quatvk/version.hpp
    $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
  # GLM: radians everywhere, quaternions x,y,z,w in memory (GLM's default layout).
  target_compile_definitions(${target} PUBLIC GLM_FORCE_RADIANS GLM_ENABLE_EXPERIMENTAL)
  target_compile_features(${target} PUBLIC cxx_std_20)
  target_link_libraries(${target} PUBLIC glm::glm)
endfunction()

configure_file(${PROJECT_SOURCE_DIR}/include/quatvk/version.hpp.in ${PROJECT_BINARY_DIR}/include/quatvk/version.hpp @ONLY)

# --- Shaders: GLSL -> SPIR-V (glslangValidator) -> spirv-val -> C++ arrays in the library.
file(GLOB QUATVK_SHADERS CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/shaders/*.comp)
quatvk_embed_shaders(quatvk_shaders SOURCES ${QUATVK_SHADERS})
quatvk_warnings(quatvk_shaders)

# --- One object library per part, so each part builds and is tested on its own. src/ (internal
# headers such as "gpu/compute.hpp") and shaders/ (shared.h) are private to the parts; only
# include/ is public.
function(quatvk_part name dir)
  file(GLOB srcs CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/src/${dir}/*.cpp)
  if(NOT srcs)  # a part still being written
    set(srcs ${PROJECT_BINARY_DIR}/generated/empty_${name}.cpp)
    file(WRITE ${srcs} "// src/${dir} has no sources yet\n")
  endif()
  add_library(${name} OBJECT ${srcs})
  # shaders/ for shared.h, the constants C++ and GLSL agree on.
  target_include_directories(${name} PRIVATE ${PROJECT_SOURCE_DIR}/src ${PROJECT_SOURCE_DIR}/shaders)
  quatvk_public_usage(${name})
  quatvk_warnings(${name})
  set_target_properties(${name} PROPERTIES POSITION_INDEPENDENT_CODE ON)
endfunction()

# Each part links what its sources use: the CPU library needs GLM only (no Vulkan).
quatvk_part(quatvk_math math)
# The GPU layer needs Vulkan's headers only (Vulkan::Headers, FindVulkan since CMake 3.21): it
# dlopens libvulkan at run time (src/gpu/vk.hpp).
# compare.cpp uses the CPU library.
quatvk_part(quatvk_gpu gpu)
target_link_libraries(quatvk_gpu
  PUBLIC quatvk_math Vulkan::Headers
  PRIVATE quatvk_shaders Threads::Threads ${CMAKE_DL_LIBS})
# The GPU sampler runs its own shaders through "gpu/compute.hpp".
quatvk_part(quatvk_anim anim)
target_link_libraries(quatvk_anim PUBLIC quatvk_math PRIVATE quatvk_gpu quatvk_shaders)
# quatvk/vulkan.hpp, the embedding interface over both engines (src/vulkan/interop.cpp).
quatvk_part(quatvk_vulkan vulkan)
target_link_libraries(quatvk_vulkan PUBLIC quatvk_math Vulkan::Headers PRIVATE quatvk_gpu quatvk_anim quatvk_shaders)
# The importer builds anim::Clip and anim::Skeleton.
quatvk_part(quatvk_import import)
target_link_libraries(quatvk_import
  PUBLIC quatvk_anim quatvk_math
  PRIVATE TinyGLTF::TinyGLTF meshoptimizer::meshoptimizer nlohmann_json::nlohmann_json)

# The library: every part's object files and the embedded SPIR-V in one libquatvk.a, so an
# installed quatvk needs no shader files and no other quatvk library. The object libraries are
# internal (not installed); quatvk states its own usage requirements and link dependencies.
add_library(quatvk STATIC)
target_sources(quatvk PRIVATE
  $<TARGET_OBJECTS:quatvk_math> $<TARGET_OBJECTS:quatvk_gpu> $<TARGET_OBJECTS:quatvk_anim>
  $<TARGET_OBJECTS:quatvk_vulkan> $<TARGET_OBJECTS:quatvk_import> $<TARGET_OBJECTS:quatvk_shaders>)
set_target_properties(quatvk PROPERTIES LINKER_LANGUAGE CXX POSITION_INDEPENDENT_CODE ON)
quatvk_public_usage(quatvk)
# Vulkan::Headers is public for <quatvk/vulkan.hpp> (Vulkan handles at the API); the private
# libraries appear in the export as $<LINK_ONLY:...> (quatvkConfig.cmake finds them).
target_link_libraries(quatvk
  PUBLIC Vulkan::Headers
  PRIVATE TinyGLTF::TinyGLTF meshoptimizer::meshoptimizer Threads::Threads ${CMAKE_DL_LIBS})
add_library(quatvk::quatvk ALIAS quatvk)

# --- The assimp importer (src/import/assimp: FBX, BVH, Collada, .x, SMD → gltf::Asset), an
# optional library of its own, quatvk::assimp, so that libquatvk never links assimp.
find_package(assimp QUIET)
option(QUATVK_ASSIMP "Build the assimp importer quatvk::assimp (libassimp-dev)" ${assimp_FOUND})
if(QUATVK_ASSIMP)
  if(NOT assimp_FOUND)
    find_package(assimp REQUIRED)
  endif()
  file(GLOB QUATVK_ASSIMP_SOURCES CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/src/import/assimp/*.cpp)
  add_library(quatvk_assimp STATIC ${QUATVK_ASSIMP_SOURCES})
  target_include_directories(quatvk_assimp PRIVATE ${PROJECT_SOURCE_DIR}/src)
  # libtinygltf before libassimp on every link line: Debian's libdraco (which libassimp links)
  # exports its own copy of tinygltf, of another layout, and the linker binds quatvk's glTF
  # importer to the first library that defines its symbols (tests/import/assimp checks which).
  target_link_libraries(quatvk_assimp PUBLIC quatvk PRIVATE TinyGLTF::TinyGLTF assimp::assimp)
  # Installed as libquatvk-assimp.a, exported as quatvk::assimp.
  set_target_properties(quatvk_assimp PROPERTIES OUTPUT_NAME quatvk-assimp EXPORT_NAME assimp POSITION_INDEPENDENT_CODE ON)
  quatvk_warnings(quatvk_assimp)
  add_library(quatvk::assimp ALIAS quatvk_assimp)
endif()

# --- The command-line tool (built as build/quatvk).
if(QUATVK_BUILD_TOOLS)
  # The renderer (src/render) is the tool's: a host application of quatvk's embedding interface,
  # with its own shaders, not part of the library.
  find_path(QUATVK_STB_INCLUDE stb_image_write.h PATH_SUFFIXES stb REQUIRED)
  find_library(QUATVK_STB_LIBRARY stb REQUIRED)
  find_package(glfw3 3.3 REQUIRED)  # the viewer's window (quatvk view)
  file(GLOB QUATVK_RENDER_SHADERS CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/shaders/render/*.vert
       ${PROJECT_SOURCE_DIR}/shaders/render/*.frag)
  quatvk_embed_shaders(quatvk_render_shaders SOURCES ${QUATVK_RENDER_SHADERS})
  quatvk_warnings(quatvk_render_shaders)
  # The benchmark (src/bench, `quatvk bench`) is the tool's too, with shaders of its own
  # (bench/shaders: a copy shader, the layout probes) kept out of the installed library. Its CPU
  # peer is built with -fno-math-errno (GCC vectorizes nothing with sqrt's errno).
  file(GLOB QUATVK_BENCH_SHADERS CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/bench/shaders/*.comp)
  quatvk_embed_shaders(quatvk_bench_shaders SOURCES ${QUATVK_BENCH_SHADERS})
  quatvk_warnings(quatvk_bench_shaders)
  file(GLOB QUATVK_BENCH_PART_SOURCES CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/src/bench/*.cpp)
  add_library(quatvk_benchmark OBJECT ${QUATVK_BENCH_PART_SOURCES})
  target_include_directories(quatvk_benchmark PRIVATE ${PROJECT_SOURCE_DIR}/src ${PROJECT_SOURCE_DIR}/shaders)
  target_link_libraries(quatvk_benchmark PUBLIC quatvk::quatvk PRIVATE quatvk_bench_shaders Threads::Threads
                        nlohmann_json::nlohmann_json)
  set_source_files_properties(${PROJECT_SOURCE_DIR}/src/bench/cpu_peers.cpp PROPERTIES COMPILE_OPTIONS "-fno-math-errno")
  quatvk_warnings(quatvk_benchmark)

  file(GLOB QUATVK_TOOL_SOURCES CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/src/tools/*.cpp ${PROJECT_SOURCE_DIR}/src/render/*.cpp)
  add_executable(quatvk_cli ${QUATVK_TOOL_SOURCES} $<TARGET_OBJECTS:quatvk_benchmark> ${QUATVK_KEEP_LOADED})
  set_target_properties(quatvk_cli PROPERTIES OUTPUT_NAME quatvk)
  target_include_directories(quatvk_cli PRIVATE ${PROJECT_SOURCE_DIR}/src ${QUATVK_STB_INCLUDE})
  if(QUATVK_ASSIMP)  # FBX, BVH, ... straight into build, info, sample, skin, render and view
    target_link_libraries(quatvk_cli PRIVATE quatvk::assimp)
    target_compile_definitions(quatvk_cli PRIVATE QUATVK_HAVE_ASSIMP=1)
  endif()
  target_link_libraries(quatvk_cli PRIVATE quatvk::quatvk quatvk_render_shaders quatvk_bench_shaders Threads::Threads
                        CLI11::CLI11 nlohmann_json::nlohmann_json
                        ${QUATVK_STB_LIBRARY} glfw ${CMAKE_DL_LIBS})
  quatvk_warnings(quatvk_cli)
endif()

# --- Benchmarks (built, not run by ctest). Their own shaders stay out of the installed library.
if(QUATVK_BUILD_BENCH)
  if(NOT TARGET quatvk_bench_shaders)  # made with the tool when it is built
    file(GLOB QUATVK_BENCH_SHADERS CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/bench/shaders/*.comp)
    quatvk_embed_shaders(quatvk_bench_shaders SOURCES ${QUATVK_BENCH_SHADERS})
    quatvk_warnings(quatvk_bench_shaders)
  endif()
  file(GLOB QUATVK_BENCH_SOURCES CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/bench/*.cpp)
  foreach(src ${QUATVK_BENCH_SOURCES})
    get_filename_component(name ${src} NAME_WE)
    add_executable(${name} ${src} ${QUATVK_KEEP_LOADED})
    # bench_batch runs a pipeline of its own through the internal "gpu/compute.hpp".
    target_include_directories(${name} PRIVATE ${PROJECT_SOURCE_DIR}/src)
    target_link_libraries(${name} PRIVATE quatvk::quatvk quatvk_bench_shaders)
    quatvk_warnings(${name})
  endforeach()
endif()

if(QUATVK_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()

# After the tests: the examples register themselves as tests when they are built.
if(QUATVK_BUILD_EXAMPLES)
  add_subdirectory(examples)
endif()

if(QUATVK_FUZZ)
  add_subdirectory(tests/fuzz)
endif()

if(QUATVK_INSTALL)
  include(${PROJECT_SOURCE_DIR}/cmake/Install.cmake)
endif()

cmake_minimum_required(VERSION 3.25)
project(quatvk VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "" FORCE)
endif()

option(QUATVK_WERROR "Treat warnings as errors (CI)" OFF)
option(QUATVK_BUILD_TESTS "Build the test suite" ON)

add_compile_options(-Wall -Wextra -Wpedantic)
if(QUATVK_WERROR)
  add_compile_options(-Werror)
endif()

# Everything from Debian's packages, nothing vendored or downloaded.
find_package(glm REQUIRED)
find_package(Vulkan REQUIRED COMPONENTS glslangValidator)
find_package(TinyGLTF REQUIRED)
find_package(nlohmann_json REQUIRED)
find_package(CLI11 REQUIRED)
find_package(Threads REQUIRED)
find_program(SPIRV_VAL spirv-val REQUIRED)

# GLM: radians everywhere, quaternions x,y,z,w in memory (GLM's default layout).
add_compile_definitions(GLM_FORCE_RADIANS GLM_ENABLE_EXPERIMENTAL)

include(cmake/EmbedShaders.cmake)

# --- Shaders: GLSL -> SPIR-V (glslangValidator) -> spirv-val -> C++ arrays in the library.
file(GLOB QUATVK_SHADERS CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/shaders/*.comp)
quatvk_embed_shaders(quatvk_shaders SOURCES ${QUATVK_SHADERS})

# --- One object library per part, so each part builds and is tested on its own.
function(quatvk_part name dir)
  file(GLOB srcs CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/src/${dir}/*.cpp)
  if(NOT srcs)  # a part still being written
    set(srcs ${CMAKE_BINARY_DIR}/generated/empty_${name}.cpp)
    file(WRITE ${srcs} "// src/${dir} has no sources yet\n")
  endif()
  add_library(${name} OBJECT ${srcs})
  target_include_directories(${name} PUBLIC ${CMAKE_SOURCE_DIR}/include ${CMAKE_SOURCE_DIR}/src)
  target_link_libraries(${name} PUBLIC glm::glm ${ARGN})
  set_target_properties(${name} PROPERTIES POSITION_INDEPENDENT_CODE ON)
endfunction()

quatvk_part(quatvk_math math)
quatvk_part(quatvk_gpu gpu Vulkan::Vulkan quatvk_shaders Threads::Threads)
quatvk_part(quatvk_anim anim quatvk_shaders)
quatvk_part(quatvk_import import TinyGLTF::TinyGLTF nlohmann_json::nlohmann_json)

# The library is the union of the parts' object files and the embedded SPIR-V.
file(WRITE ${CMAKE_BINARY_DIR}/generated/quatvk_library.cpp "// quatvk: see src/*/ for the parts\n")
add_library(quatvk STATIC ${CMAKE_BINARY_DIR}/generated/quatvk_library.cpp $<TARGET_OBJECTS:quatvk_shaders>)
target_link_libraries(quatvk PUBLIC quatvk_math quatvk_gpu quatvk_anim quatvk_import)
target_include_directories(quatvk PUBLIC ${CMAKE_SOURCE_DIR}/include ${CMAKE_SOURCE_DIR}/src)
add_library(quatvk::quatvk ALIAS quatvk)

# --- The command-line tool.
file(GLOB QUATVK_TOOL_SOURCES CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/src/tools/*.cpp)
add_executable(quatvk_cli ${QUATVK_TOOL_SOURCES})
set_target_properties(quatvk_cli PROPERTIES OUTPUT_NAME quatvk)
target_link_libraries(quatvk_cli PRIVATE quatvk::quatvk CLI11::CLI11 nlohmann_json::nlohmann_json)

# --- Benchmarks (built, not run by ctest). Their own shaders stay out of the library.
file(GLOB QUATVK_BENCH_SHADERS CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/bench/shaders/*.comp)
quatvk_embed_shaders(quatvk_bench_shaders SOURCES ${QUATVK_BENCH_SHADERS})
file(GLOB QUATVK_BENCH_SOURCES CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/bench/*.cpp)
foreach(src ${QUATVK_BENCH_SOURCES})
  get_filename_component(name ${src} NAME_WE)
  add_executable(${name} ${src})
  target_link_libraries(${name} PRIVATE quatvk::quatvk quatvk_bench_shaders)
endforeach()

if(QUATVK_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()

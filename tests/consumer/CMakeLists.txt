# A project outside quatvk that uses it, as a user's would (run by tests/consumer/run.sh):
#   -DQUATVK_CONSUMER_MODE=find_package      an installed quatvk (CMAKE_PREFIX_PATH=<prefix>)
#   -DQUATVK_CONSUMER_MODE=add_subdirectory  quatvk's source tree (-DQUATVK_SOURCE=<dir>)
# (pkg-config is checked with a plain compiler command line in run.sh.)
cmake_minimum_required(VERSION 3.25)
project(quatvk_consumer LANGUAGES CXX)

set(QUATVK_CONSUMER_MODE "find_package" CACHE STRING "How to get quatvk: find_package or add_subdirectory")
set_property(CACHE QUATVK_CONSUMER_MODE PROPERTY STRINGS find_package add_subdirectory)
set(QUATVK_SOURCE "" CACHE PATH "quatvk's source tree, for add_subdirectory")
option(CONSUMER_WERROR "Warnings are errors in the consumer's own code" OFF)

if(QUATVK_CONSUMER_MODE STREQUAL "find_package")
  find_package(quatvk 0.2 CONFIG REQUIRED)
  message(STATUS "quatvk ${quatvk_VERSION} from ${quatvk_DIR}")
elseif(QUATVK_CONSUMER_MODE STREQUAL "add_subdirectory")
  if(NOT IS_DIRECTORY "${QUATVK_SOURCE}")
    message(FATAL_ERROR "QUATVK_SOURCE: quatvk's source tree, not '${QUATVK_SOURCE}'")
  endif()
  add_subdirectory(${QUATVK_SOURCE} quatvk)
else()
  message(FATAL_ERROR "QUATVK_CONSUMER_MODE: find_package or add_subdirectory, not '${QUATVK_CONSUMER_MODE}'")
endif()

add_executable(consumer main.cpp)
# No CMAKE_CXX_STANDARD here: quatvk::quatvk's compile features ask for C++20.
target_link_libraries(consumer PRIVATE quatvk::quatvk)
target_compile_options(consumer PRIVATE -Wall -Wextra -Wpedantic $<$<BOOL:${CONSUMER_WERROR}>:-Werror>)
install(TARGETS consumer)

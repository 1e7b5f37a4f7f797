# Small complete programs of the README's "Using quatvk in your project": each prints one line,
# "ok: ..." with its worst error and the bound, "FAIL: ..." (exit 1) over it, or "skipped: no
# Vulkan device (...)". Between "// [readme]" and "// [/readme]" lies what the README shows.
# The host renderer of frames_in_flight and gpu_driven (host_device.hpp) opens libvulkan.so.1
# itself, as quatvk does: nothing links against the loader.
foreach(name batch crowd stages frames_in_flight gpu_driven skin_cache)
  add_executable(example_${name} ${name}.cpp ${QUATVK_KEEP_LOADED})
  target_link_libraries(example_${name} PRIVATE quatvk::quatvk ${CMAKE_DL_LIBS})
  quatvk_warnings(example_${name})
  if(QUATVK_BUILD_TESTS)
    # Validation on: batch and crowd fail on any message of quatvk's devices, frames_in_flight
    # and gpu_driven on any message to the host renderer's messenger.
    add_test(NAME "example: ${name}" COMMAND example_${name})
    set_tests_properties("example: ${name}" PROPERTIES
      ENVIRONMENT QUATVK_VALIDATION=1
      SKIP_REGULAR_EXPRESSION "skipped: "
      TIMEOUT 300)
  endif()
endforeach()

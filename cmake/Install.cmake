# Install rules (QUATVK_INSTALL): libquatvk.a, the public headers, the quatvk program, a CMake
# package (find_package(quatvk CONFIG) -> quatvk::quatvk) and quatvk.pc for pkg-config.
# Internal headers (src/) and shader sources are not installed: the SPIR-V is inside libquatvk.a.
include(CMakePackageConfigHelpers)

set(QUATVK_CMAKE_DIR ${CMAKE_INSTALL_LIBDIR}/cmake/quatvk)

install(TARGETS quatvk EXPORT quatvkTargets
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR})
if(TARGET quatvk_cli)
  # Installed as a program, not exported: a consumer links the library, it does not build on the tool.
  install(TARGETS quatvk_cli RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
endif()
install(DIRECTORY ${PROJECT_SOURCE_DIR}/include/quatvk
  DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}
  FILES_MATCHING PATTERN "*.hpp" PATTERN "assimp.hpp" EXCLUDE)
install(FILES ${PROJECT_BINARY_DIR}/include/quatvk/version.hpp
  DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/quatvk)
install(FILES ${PROJECT_SOURCE_DIR}/LICENSE
  DESTINATION ${CMAKE_INSTALL_DATADIR}/doc/quatvk)

install(EXPORT quatvkTargets NAMESPACE quatvk:: DESTINATION ${QUATVK_CMAKE_DIR})

# The optional importer (QUATVK_ASSIMP): its library, header, targets file (included by
# quatvkConfig.cmake for find_package(quatvk COMPONENTS assimp)) and quatvk-assimp.pc. Where it
# is off none of these is installed, and the package is the same as without it.
if(TARGET quatvk_assimp)
  install(TARGETS quatvk_assimp EXPORT quatvkAssimpTargets ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR})
  install(FILES ${PROJECT_SOURCE_DIR}/include/quatvk/assimp.hpp DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/quatvk)
  install(EXPORT quatvkAssimpTargets NAMESPACE quatvk:: DESTINATION ${QUATVK_CMAKE_DIR})
endif()
configure_package_config_file(${PROJECT_SOURCE_DIR}/cmake/quatvkConfig.cmake.in
  ${PROJECT_BINARY_DIR}/quatvkConfig.cmake
  INSTALL_DESTINATION ${QUATVK_CMAKE_DIR}
  NO_SET_AND_CHECK_MACRO)
# Semantic versioning: before 1.0 a minor version may break the API (0.2 did), so a request for
# 0.1 must not accept 0.2; from 1.0 on, the same major version is compatible.
if(PROJECT_VERSION_MAJOR EQUAL 0)
  set(quatvk_compatibility SameMinorVersion)
else()
  set(quatvk_compatibility SameMajorVersion)
endif()
write_basic_package_version_file(${PROJECT_BINARY_DIR}/quatvkConfigVersion.cmake
  COMPATIBILITY ${quatvk_compatibility})
install(FILES ${PROJECT_BINARY_DIR}/quatvkConfig.cmake ${PROJECT_BINARY_DIR}/quatvkConfigVersion.cmake
  DESTINATION ${QUATVK_CMAKE_DIR})

# quatvk.pc: paths relative to the .pc file's folder (${pcfiledir}), so the installed tree can be
# moved, and `cmake --install --prefix <dir>` gives a correct file without reconfiguring.
function(quatvk_pc_path var dir)
  if(IS_ABSOLUTE "${dir}")
    set(${var} "${dir}" PARENT_SCOPE)
  else()
    set(${var} "\${prefix}/${dir}" PARENT_SCOPE)
  endif()
endfunction()
if(IS_ABSOLUTE "${CMAKE_INSTALL_LIBDIR}")
  set(QUATVK_PC_PREFIX "${CMAKE_INSTALL_PREFIX}")
else()
  file(RELATIVE_PATH QUATVK_PC_UP /p/${CMAKE_INSTALL_LIBDIR}/pkgconfig /p)
  string(REGEX REPLACE "/$" "" QUATVK_PC_UP "${QUATVK_PC_UP}")
  set(QUATVK_PC_PREFIX "\${pcfiledir}/${QUATVK_PC_UP}")
endif()
quatvk_pc_path(QUATVK_PC_LIBDIR "${CMAKE_INSTALL_LIBDIR}")
quatvk_pc_path(QUATVK_PC_INCLUDEDIR "${CMAKE_INSTALL_INCLUDEDIR}")
# libquatvk.a is static: what it links goes in Libs and Requires, not in the .private fields.
set(QUATVK_PC_LIBS " -lmeshoptimizer")
foreach(lib ${CMAKE_DL_LIBS})
  string(APPEND QUATVK_PC_LIBS " -l${lib}")
endforeach()
if(CMAKE_THREAD_LIBS_INIT)  # empty where libc has the threads (glibc 2.34+)
  string(APPEND QUATVK_PC_LIBS " ${CMAKE_THREAD_LIBS_INIT}")
endif()
configure_file(${PROJECT_SOURCE_DIR}/cmake/quatvk.pc.in ${PROJECT_BINARY_DIR}/quatvk.pc @ONLY)
install(FILES ${PROJECT_BINARY_DIR}/quatvk.pc DESTINATION ${CMAKE_INSTALL_LIBDIR}/pkgconfig)
if(TARGET quatvk_assimp)
  configure_file(${PROJECT_SOURCE_DIR}/cmake/quatvk-assimp.pc.in ${PROJECT_BINARY_DIR}/quatvk-assimp.pc @ONLY)
  install(FILES ${PROJECT_BINARY_DIR}/quatvk-assimp.pc DESTINATION ${CMAKE_INSTALL_LIBDIR}/pkgconfig)
endif()

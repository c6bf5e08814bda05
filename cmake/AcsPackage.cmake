# install() rules and the exported CMake package `acs` (included by the top-level
# CMakeLists.txt after every subdirectory, when ACS_INSTALL is ON):
#
#   find_package(acs 0.1 REQUIRED)                  acs::core
#   find_package(acs 0.1 REQUIRED COMPONENTS idl)   acs::core and acs::idl
#
#   acs::core  the flight core: include/acs/*.hpp and lib/libacs_core.a. Eigen3 is a public
#              dependency of the headers (the package config finds it). The archive holds
#              machine code only: the core is built with GCC fat LTO objects
#              (src/core/CMakeLists.txt) and the installed copy has the GIMPLE bytecode
#              removed, so clang++ and any g++ link it (see "LTO" below).
#   acs::idl   (ACS_WITH_DDS builds) the DDS types: idlc's acs.h in include/acs/idl (on the
#              include path, so `#include "acs.h"` as in the tree) and lib/libacs_idl.a with
#              the type descriptors; CycloneDDS is a public dependency.
#   programs   bin/acs_task and bin/acs_sim when this configuration builds them (not
#              exported: nothing links them).
#
# Not installed: the task's headers (include/acs/task) and libraries. They are the task's
# internals, not an interface a downstream project builds against: they need the generated
# acs.h, Cyclone DDS, toml++ and OpenSSL, and their include directories name the source tree
# (src/task/CMakeLists.txt), so exporting them would mean exporting four libraries and four
# more dependencies for no consumer. The task ships as the program.
#
# Install components (for packaging, issue 14 item 2): devel (headers, libraries, package
# files), task (acs_task), sim (acs_sim).
include(CMakePackageConfigHelpers)

set(ACS_INSTALL_CMAKEDIR "${CMAKE_INSTALL_LIBDIR}/cmake/acs" CACHE STRING
    "Where the acs CMake package files are installed (relative to the prefix)")
mark_as_advanced(ACS_INSTALL_CMAKEDIR)

# ---------------------------------------------------------------------------- acs::core
install(TARGETS acs_core EXPORT acsCoreTargets
        ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR} COMPONENT devel)
install(DIRECTORY ${PROJECT_SOURCE_DIR}/include/acs/
        DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/acs COMPONENT devel
        FILES_MATCHING PATTERN "*.hpp"
        PATTERN "task" EXCLUDE)

# LTO. GCC's -flto writes slim objects by default (GIMPLE bytecode only): only the same GCC
# can link them, and clang's link fails ("plugin needed to handle lto object"). The core is
# compiled with -ffat-lto-objects, so its objects also hold machine code; the in-tree
# programs are still optimized at link time from the bytecode. The installed archive has the
# bytecode sections removed, which leaves an ordinary archive: no dependency on the GCC
# version that built it (another GCC's lto1 refuses a foreign bytecode version) and half the
# size. Debian's dh_strip does the same to -dev packages' static libraries.
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
  if(CMAKE_OBJCOPY)
    set(_acs_objcopy "${CMAKE_OBJCOPY}")
    set(_acs_libdir "${CMAKE_INSTALL_LIBDIR}")
    string(CONFIGURE [[
      set(_acs_libdir "@_acs_libdir@")
      if(NOT IS_ABSOLUTE "${_acs_libdir}")
        set(_acs_libdir "${CMAKE_INSTALL_PREFIX}/${_acs_libdir}")
      endif()
      set(_acs_archive "$ENV{DESTDIR}${_acs_libdir}/$<TARGET_FILE_NAME:acs_core>")
      message(STATUS "Removing the GCC LTO bytecode from ${_acs_archive}")
      execute_process(
        COMMAND "@_acs_objcopy@" --remove-section=.gnu.lto_* --remove-section=.gnu.debuglto_*
                "${_acs_archive}"
        RESULT_VARIABLE _acs_rc)
      if(NOT _acs_rc EQUAL 0)
        message(FATAL_ERROR "objcopy failed (${_acs_rc}) on ${_acs_archive}")
      endif()
    ]] _acs_strip_lto @ONLY)
    install(CODE "${_acs_strip_lto}" COMPONENT devel)
  else()
    message(WARNING "objcopy not found: the installed libacs_core.a keeps its LTO bytecode "
                    "(fat objects: still linkable by clang and by this GCC)")
  endif()
endif()
# A clang build with IPO (-flto=thin) would install LLVM bitcode, which only clang links;
# clang 14 has no fat LTO objects. The package is built with GCC (tests/downstream/run.sh).

install(EXPORT acsCoreTargets NAMESPACE acs:: DESTINATION ${ACS_INSTALL_CMAKEDIR}
        FILE acsCoreTargets.cmake COMPONENT devel)

# ---------------------------------------------------------------------------- acs::idl
if(TARGET acs_idl)
  get_target_property(_acs_idl_outputs acs_idl_generated INTERFACE_SOURCES)
  set(_acs_idl_headers ${_acs_idl_outputs})
  list(FILTER _acs_idl_headers INCLUDE REGEX "\\.h$")
  install(FILES ${_acs_idl_headers} DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/acs/idl
          COMPONENT devel)
  # idlc writes absolute paths into the header's comment ("File name: <build>/idl/acs.h",
  # "Source: <source>/idl/acs.idl"): the installed copy names them relative to the build and
  # the source tree, so the package does not carry the build machine's paths (and is the
  # same wherever it is built). The build tree first: it may lie inside the source tree.
  set(_acs_incdir "${CMAKE_INSTALL_INCLUDEDIR}")
  set(_acs_bin "${PROJECT_BINARY_DIR}/")
  set(_acs_src "${PROJECT_SOURCE_DIR}/")
  string(CONFIGURE [[
    set(_acs_incdir "@_acs_incdir@")
    if(NOT IS_ABSOLUTE "${_acs_incdir}")
      set(_acs_incdir "${CMAKE_INSTALL_PREFIX}/${_acs_incdir}")
    endif()
    foreach(_acs_h IN ITEMS @_acs_idl_headers@)
      get_filename_component(_acs_name "${_acs_h}" NAME)
      set(_acs_file "$ENV{DESTDIR}${_acs_incdir}/acs/idl/${_acs_name}")
      file(READ "${_acs_file}" _acs_text)
      string(REPLACE "@_acs_bin@" "" _acs_text "${_acs_text}")
      string(REPLACE "@_acs_src@" "" _acs_text "${_acs_text}")
      file(WRITE "${_acs_file}" "${_acs_text}")
    endforeach()
  ]] _acs_idl_paths @ONLY)
  install(CODE "${_acs_idl_paths}" COMPONENT devel)
  install(TARGETS acs_idl EXPORT acsIdlTargets
          ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR} COMPONENT devel)
  install(EXPORT acsIdlTargets NAMESPACE acs:: DESTINATION ${ACS_INSTALL_CMAKEDIR}
          FILE acsIdlTargets.cmake COMPONENT devel)
endif()

# ---------------------------------------------------------------------------- programs
if(TARGET acs_task)
  install(TARGETS acs_task RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR} COMPONENT task)
endif()
if(TARGET acs_sim)
  install(TARGETS acs_sim RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR} COMPONENT sim)
endif()

# ---------------------------------------------------------------------------- package files
configure_package_config_file(${CMAKE_CURRENT_LIST_DIR}/acsConfig.cmake.in
  ${PROJECT_BINARY_DIR}/acsConfig.cmake
  INSTALL_DESTINATION ${ACS_INSTALL_CMAKEDIR}
  NO_SET_AND_CHECK_MACRO)
# 0.x: a minor version may break the interface, so 0.1.z satisfies a request for 0.1 only.
write_basic_package_version_file(${PROJECT_BINARY_DIR}/acsConfigVersion.cmake
  VERSION ${PROJECT_VERSION} COMPATIBILITY SameMinorVersion)
install(FILES ${PROJECT_BINARY_DIR}/acsConfig.cmake ${PROJECT_BINARY_DIR}/acsConfigVersion.cmake
        DESTINATION ${ACS_INSTALL_CMAKEDIR} COMPONENT devel)

# SPDX-License-Identifier: Apache-2.0
# install() rules and the exported CMake package `acs` (included by the top-level
# CMakeLists.txt after every subdirectory, when ACS_INSTALL is ON):
#
#   find_package(acs 0.2 REQUIRED)                  acs::core, acs::version
#   find_package(acs 0.2 REQUIRED COMPONENTS idl)   and acs::idl
#
#   acs::core  the flight core: include/acs/*.hpp and lib/libacs_core.a. Eigen3 is a public
#              dependency of the headers (the package config finds it). The archive holds
#              machine code only: the core is built with GCC fat LTO objects
#              (src/core/CMakeLists.txt) and the installed copy has the GIMPLE bytecode
#              removed, so clang++ and any g++ link it (see "LTO" below).
#   acs::idl   (ACS_WITH_DDS builds) the DDS types: idlc's acs.h in include/acs/idl (on the
#              include path, so `#include "acs.h"` as in the tree) and lib/libacs_idl.a with
#              the type descriptors; CycloneDDS is a public dependency.
#   acs::version  include/acs/version.hpp and lib/libacs_version.a: the version and the
#              build's git description (cmake/AcsVersion.cmake), in the core's export set.
#   programs   bin/acs_task, bin/acs_ctl and bin/acs_sim when this configuration builds them
#              (not exported: nothing links them), and their man pages (help2man,
#              ACS_MAN_PAGES).
#   system     (task) etc/acs/acs.toml, etc/acs/cyclonedds.xml, etc/default/acs-task, the
#              systemd unit lib/systemd/system/acs-task.service and the system user
#              lib/sysusers.d/acs.conf; (sim) share/acs/scenarios and the controller
#              configurations they name. "System files" below says where they go.
#
# Not installed: the task's headers (include/acs/task) and libraries. They are the task's
# internals, not an interface a downstream project builds against: they need the generated
# acs.h, Cyclone DDS, toml++ and OpenSSL, and their include directories name the source tree
# (src/task/CMakeLists.txt), so exporting them would mean exporting four libraries and four
# more dependencies for no consumer. The task ships as the program.
#
# Install components (for packaging, issue 14 item 2; cmake/AcsCPack.cmake makes one Debian
# package of each): devel (headers, libraries, package files), task (acs_task, acs_ctl, their
# configuration, unit and user), sim (acs_sim, the scenarios).
include(CMakePackageConfigHelpers)

set(ACS_INSTALL_CMAKEDIR "${CMAKE_INSTALL_LIBDIR}/cmake/acs" CACHE STRING
    "Where the acs CMake package files are installed (relative to the prefix)")
mark_as_advanced(ACS_INSTALL_CMAKEDIR)

# ---------------------------------------------------------------------------- acs::core
install(TARGETS acs_core EXPORT acsCoreTargets
        ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR} COMPONENT devel)
# version.hpp goes with its library (acs_version is not defined in a subproject's default
# "core only" configuration).
if(TARGET acs_version)
  set(_acs_version_header_rule "")
  install(TARGETS acs_version EXPORT acsCoreTargets
          ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR} COMPONENT devel)
else()
  set(_acs_version_header_rule PATTERN "version.hpp" EXCLUDE)
endif()
install(DIRECTORY ${PROJECT_SOURCE_DIR}/include/acs/
        DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/acs COMPONENT devel
        FILES_MATCHING PATTERN "*.hpp"
        PATTERN "task" EXCLUDE
        ${_acs_version_header_rule})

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
# Evaluated after every subdirectory, so acs_ctl (src/ctl) is seen when that directory
# defines it, and skipped gracefully when it does not exist (yet).
if(TARGET acs_task)
  install(TARGETS acs_task RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR} COMPONENT task)
endif()
if(TARGET acs_ctl)
  install(TARGETS acs_ctl RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR} COMPONENT task)
endif()
if(TARGET acs_sim)
  install(TARGETS acs_sim RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR} COMPONENT sim)
endif()

# ---------------------------------------------------------------------------- man pages
# help2man at build time: acs_task.1, acs_ctl.1 (when the target exists), acs_sim.1, from each
# program's --help, gzip -9n compressed (Debian policy) into <build>/man and installed to
# share/man/man1 with the program's component. The version line is the project version
# (--version-string), not the program's --version: the page does not change with every
# commit's git description and does not depend on when --version was added to a program.
# Cross builds run the programs through CMAKE_CROSSCOMPILING_EMULATOR (qemu-aarch64); a cross
# build without one, or a machine without help2man, builds no man page (with a message).
find_program(ACS_HELP2MAN help2man)
mark_as_advanced(ACS_HELP2MAN)
set(_acs_man_default ON)
set(_acs_man_why "")
if(NOT ACS_HELP2MAN)
  set(_acs_man_default OFF)
  set(_acs_man_why "help2man not found (apt-get install help2man)")
elseif(CMAKE_CROSSCOMPILING AND NOT CMAKE_CROSSCOMPILING_EMULATOR)
  set(_acs_man_default OFF)
  set(_acs_man_why "cross build without CMAKE_CROSSCOMPILING_EMULATOR (help2man runs the programs)")
elseif(ACS_SANITIZE OR ACS_BUILD_FUZZ)
  # Instrumented programs are not packaged, and a sanitizer report at exit would fail help2man.
  set(_acs_man_default OFF)
  set(_acs_man_why "sanitizer or fuzzer build (ACS_SANITIZE, ACS_BUILD_FUZZ)")
endif()
option(ACS_MAN_PAGES "Generate and install man pages with help2man" ${_acs_man_default})
# A value nobody chose follows the default: a build configured before help2man was installed
# gets its man pages at the next configure (an explicit -DACS_MAN_PAGES=... stays).
if(DEFINED CACHE{_ACS_MAN_PAGES_DEFAULT} AND ACS_MAN_PAGES STREQUAL "${_ACS_MAN_PAGES_DEFAULT}"
   AND NOT ACS_MAN_PAGES STREQUAL "${_acs_man_default}")
  set(ACS_MAN_PAGES ${_acs_man_default} CACHE BOOL "Generate and install man pages with help2man" FORCE)
endif()
set(_ACS_MAN_PAGES_DEFAULT ${_acs_man_default} CACHE INTERNAL "the default ACS_MAN_PAGES had")
set(_acs_man_programs "")
foreach(_p acs_task acs_ctl acs_sim)
  if(TARGET ${_p})
    list(APPEND _acs_man_programs ${_p})
  endif()
endforeach()
if(ACS_MAN_PAGES AND _acs_man_programs)
  if(NOT ACS_HELP2MAN)
    message(FATAL_ERROR "ACS_MAN_PAGES=ON needs help2man (apt-get install help2man), or "
                        "configure with -DACS_MAN_PAGES=OFF")
  endif()
  if(CMAKE_CROSSCOMPILING AND NOT CMAKE_CROSSCOMPILING_EMULATOR)
    message(FATAL_ERROR "ACS_MAN_PAGES=ON in a cross build needs CMAKE_CROSSCOMPILING_EMULATOR")
  endif()
  # The man page's NAME line: a program may set the target property ACS_MAN_DESCRIPTION.
  set(_acs_man_name_acs_task "attitude-control task of the ACS (uniaxial pointing) over Cyclone DDS")
  set(_acs_man_name_acs_ctl "operator command tool of the ACS attitude-control task")
  set(_acs_man_name_acs_sim "plant simulator for the ACS attitude controller (scenarios, in process or over DDS)")
  set(_acs_man_component_acs_task task)
  set(_acs_man_component_acs_ctl task)
  set(_acs_man_component_acs_sim sim)
  # The emulator as a quoted shell word list, for the wrapper scripts.
  set(_acs_emulator "")
  if(CMAKE_CROSSCOMPILING)
    foreach(_w IN LISTS CMAKE_CROSSCOMPILING_EMULATOR)
      string(REPLACE "'" "'\\''" _w "${_w}")
      string(APPEND _acs_emulator "'${_w}' ")
    endforeach()
  endif()
  set(_acs_man_outputs "")
  foreach(_p IN LISTS _acs_man_programs)
    get_target_property(_desc ${_p} ACS_MAN_DESCRIPTION)
    if(NOT _desc)
      set(_desc "${_acs_man_name_${_p}}")
    endif()
    # help2man names the page after the executable it runs: a wrapper called like the program
    # (the emulator in front when cross-compiling).
    set(_wrapper "${PROJECT_BINARY_DIR}/man/run/${_p}")
    file(GENERATE OUTPUT "${_wrapper}"
         CONTENT "#!/bin/sh\nexec ${_acs_emulator}'$<TARGET_FILE:${_p}>' \"$@\"\n"
         FILE_PERMISSIONS OWNER_READ OWNER_WRITE OWNER_EXECUTE GROUP_READ GROUP_EXECUTE
                          WORLD_READ WORLD_EXECUTE)
    set(_page "${PROJECT_BINARY_DIR}/man/${_p}.1")
    add_custom_command(
      OUTPUT "${_page}" "${_page}.gz"
      COMMAND "${ACS_HELP2MAN}" --no-info --section=1 "--name=${_desc}"
              "--version-string=${PROJECT_VERSION}" "--output=${_page}" "${_wrapper}"
      COMMAND gzip -9nkf "${_page}"
      DEPENDS ${_p} "${_wrapper}"
      COMMENT "help2man: ${_p}.1"
      VERBATIM)
    list(APPEND _acs_man_outputs "${_page}.gz")
    install(FILES "${_page}.gz" DESTINATION ${CMAKE_INSTALL_MANDIR}/man1
            COMPONENT ${_acs_man_component_${_p}})
  endforeach()
  add_custom_target(acs_man_pages ALL DEPENDS ${_acs_man_outputs})
  message(STATUS "Man pages (help2man): ${_acs_man_programs}")
elseif(_acs_man_programs)
  if(_acs_man_why)
    message(STATUS "No man pages: ${_acs_man_why}")
  else()
    message(STATUS "No man pages (ACS_MAN_PAGES=OFF)")
  endif()
endif()

# ---------------------------------------------------------------------------- system files
# The task's configuration, its environment file, the systemd unit and the system user; the
# simulator's scenarios. Where the system files go depends on the prefix AT INSTALL TIME (as
# GNUInstallDirs' CMAKE_INSTALL_FULL_SYSCONFDIR does at configure time): with the prefix /usr
# (the Debian packages: cpack installs with CMAKE_INSTALL_PREFIX=/usr under DESTDIR) they
# are the system's /etc/acs, /etc/default and /lib/systemd/system (Debian 12 keeps units
# there); with any other prefix (cmake --install --prefix P, tests/downstream) they stay
# under P: P/etc/acs, P/etc/default, P/lib/systemd/system. The sysusers.d file is under the
# prefix in both cases (/usr/lib/sysusers.d).
#   _acs_install_system_file(<component> <etc|unit> <source> <directory under etc or "">
#                            <installed name>)
function(_acs_install_system_file component kind source subdir name)
  if(kind STREQUAL "etc")
    set(_dir "/etc")
    if(NOT subdir STREQUAL "")
      string(APPEND _dir "/${subdir}")
    endif()
  elseif(kind STREQUAL "unit")
    set(_dir "/lib/systemd/system")
  else()
    message(FATAL_ERROR "_acs_install_system_file: unknown kind ${kind}")
  endif()
  set(_src "${source}")
  string(CONFIGURE [[
    string(REGEX REPLACE "/+$" "" _acs_prefix "${CMAKE_INSTALL_PREFIX}")
    if(_acs_prefix STREQUAL "/usr" OR _acs_prefix STREQUAL "")
      set(_acs_prefix "")
    endif()
    file(INSTALL DESTINATION "${_acs_prefix}@_dir@" TYPE FILE RENAME "@name@"
         PERMISSIONS OWNER_READ OWNER_WRITE GROUP_READ WORLD_READ
         FILES "@_src@")
  ]] _code @ONLY)
  install(CODE "${_code}" COMPONENT ${component})
endfunction()

if(TARGET acs_task)
  # Conffiles of acs-task (cmake/acs-task.conffiles.in lists the same paths).
  _acs_install_system_file(task etc ${PROJECT_SOURCE_DIR}/config/acs.toml acs acs.toml)
  # Cyclone DDS for a board without multicast; its parameters come from the environment
  # file below (the unit's EnvironmentFile).
  _acs_install_system_file(task etc ${PROJECT_SOURCE_DIR}/config/cyclonedds-board-unicast.xml
                           acs cyclonedds.xml)
  _acs_install_system_file(task etc ${PROJECT_SOURCE_DIR}/config/acs-task.default
                           default acs-task)
  _acs_install_system_file(task unit ${PROJECT_SOURCE_DIR}/config/systemd/acs-task.service
                           "" acs-task.service)
  install(FILES ${PROJECT_SOURCE_DIR}/config/systemd/acs-sysusers.conf
          DESTINATION lib/sysusers.d RENAME acs.conf COMPONENT task)
endif()

if(TARGET acs_sim)
  # share/acs keeps the layout of config/: scenarios/ and, next to it, the controller
  # configurations. A scenario names its controller configuration relative to its own
  # directory ([scenario] controller_config = "../acs.toml", resolved by sim/scenario from
  # the scenario file's directory), so share/acs/scenarios/example1.toml finds
  # share/acs/acs.toml exactly as config/scenarios/example1.toml finds config/acs.toml. The
  # configurations installed are the ones the scenarios name (read here), so a new scenario
  # brings its own.
  file(GLOB _acs_scenarios CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/config/scenarios/*.toml)
  install(FILES ${_acs_scenarios} DESTINATION ${CMAKE_INSTALL_DATADIR}/acs/scenarios
          COMPONENT sim)
  set(_acs_sim_configs "")
  foreach(_s IN LISTS _acs_scenarios)
    file(STRINGS "${_s}" _line REGEX "^[ \t]*controller_config[ \t]*=")
    if(NOT _line MATCHES "controller_config[ \t]*=[ \t]*\"([^\"]+)\"")
      message(FATAL_ERROR "${_s}: no [scenario] controller_config = \"...\" line found (the "
                          "acs-sim package installs the configuration it names)")
    endif()
    set(_c "${CMAKE_MATCH_1}")
    if(IS_ABSOLUTE "${_c}")
      message(FATAL_ERROR "${_s}: controller_config = \"${_c}\" is absolute: the installed "
                          "scenario would name a path outside the package")
    endif()
    get_filename_component(_c "${PROJECT_SOURCE_DIR}/config/scenarios/${_c}" ABSOLUTE)
    file(RELATIVE_PATH _rel "${PROJECT_SOURCE_DIR}/config" "${_c}")
    if(_rel MATCHES "^\\.\\./" OR NOT EXISTS "${_c}")
      message(FATAL_ERROR "${_s}: controller_config names ${_c}, which is not a file under "
                          "config/ (the installed layout share/acs mirrors config/)")
    endif()
    list(APPEND _acs_sim_configs "${_rel}")
  endforeach()
  list(REMOVE_DUPLICATES _acs_sim_configs)
  foreach(_rel IN LISTS _acs_sim_configs)
    get_filename_component(_reldir "${_rel}" DIRECTORY)
    install(FILES ${PROJECT_SOURCE_DIR}/config/${_rel}
            DESTINATION ${CMAKE_INSTALL_DATADIR}/acs/${_reldir} COMPONENT sim)
  endforeach()
endif()

# ---------------------------------------------------------------------------- package files
configure_package_config_file(${CMAKE_CURRENT_LIST_DIR}/acsConfig.cmake.in
  ${PROJECT_BINARY_DIR}/acsConfig.cmake
  INSTALL_DESTINATION ${ACS_INSTALL_CMAKEDIR}
  NO_SET_AND_CHECK_MACRO)
# 0.x: a minor version may break the interface, so 0.2.z satisfies a request for 0.2 only.
write_basic_package_version_file(${PROJECT_BINARY_DIR}/acsConfigVersion.cmake
  VERSION ${PROJECT_VERSION} COMPATIBILITY SameMinorVersion)
install(FILES ${PROJECT_BINARY_DIR}/acsConfig.cmake ${PROJECT_BINARY_DIR}/acsConfigVersion.cmake
        DESTINATION ${ACS_INSTALL_CMAKEDIR} COMPONENT devel)

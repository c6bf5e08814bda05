# SPDX-License-Identifier: Apache-2.0
# Debian packages (issue 14 item 2), one per install component of cmake/AcsPackage.cmake:
#
#   acs-task    (task)   /usr/bin/acs_task, /usr/bin/acs_ctl (when built), the conffiles
#                        /etc/acs/acs.toml, /etc/acs/cyclonedds.xml, /etc/default/acs-task,
#                        /lib/systemd/system/acs-task.service (not enabled, not started),
#                        the system user acs (/usr/lib/sysusers.d/acs.conf, created by the
#                        postinst), the man pages
#   acs-sim     (sim)    /usr/bin/acs_sim, /usr/share/acs/scenarios/*.toml and the controller
#                        configurations they name (/usr/share/acs/*.toml), the man page
#   libacs-dev  (devel)  the headers, libacs_core.a, libacs_version.a, libacs_idl.a, the CMake
#                        package (/usr/lib/cmake/acs)
#
#   cmake --build <build> && (cd <build> && cpack -G DEB)    → <name>_<version>-1_<arch>.deb
#   tests/package/run.sh <build> [<aarch64 build>]            builds, installs, flies, purges
#
# Version: the project version (top-level project()), Debian revision ACS_DEB_REVISION.
# Architecture: the build's (dpkg-architecture for CMAKE_LIBRARY_ARCHITECTURE: amd64 natively,
# arm64 from the aarch64 preset). Depends: dpkg-shlibdeps over the programs (Cyclone DDS's
# libddsc0debian, libstdc++6, libc6, ...; it reads the arm64 libraries of Debian multiarch for
# an arm64 build), plus what it cannot see: the user-creation tools of the postinst, and for
# libacs-dev the headers the CMake package finds (libeigen3-dev, cyclonedds-dev).
# Needs dpkg-dev (dpkg-shlibdeps) and file (CPack finds the ELF files with it) at cpack time.
# The programs are stripped in the packages (as dh_strip does); the build tree keeps its
# debug information.

# Debian packages are for Linux targets; a bare-metal build (cortex-m7) installs the core only.
if(NOT CMAKE_SYSTEM_NAME STREQUAL "Linux")
  return()
endif()

set(ACS_DEB_MAINTAINER "ACS flight software <acs-flight@localhost>" CACHE STRING
    "Maintainer field of the Debian packages")
set(ACS_DEB_REVISION "1" CACHE STRING "Debian revision of the packages (<version>-<revision>)")
mark_as_advanced(ACS_DEB_MAINTAINER ACS_DEB_REVISION)

# ---------------------------------------------------------------------------- architecture
set(_acs_deb_arch "")
find_program(ACS_DPKG_ARCHITECTURE dpkg-architecture)
mark_as_advanced(ACS_DPKG_ARCHITECTURE)
if(ACS_DPKG_ARCHITECTURE AND CMAKE_LIBRARY_ARCHITECTURE)
  execute_process(
    COMMAND "${ACS_DPKG_ARCHITECTURE}" -t "${CMAKE_LIBRARY_ARCHITECTURE}" -qDEB_HOST_ARCH
    RESULT_VARIABLE _rc OUTPUT_VARIABLE _acs_deb_arch ERROR_QUIET
    OUTPUT_STRIP_TRAILING_WHITESPACE)
  if(NOT _rc EQUAL 0)
    set(_acs_deb_arch "")
  endif()
endif()
if(_acs_deb_arch STREQUAL "")
  # No dpkg-dev at configure time: the processor names Debian uses for its Linux ports.
  set(_acs_p "${CMAKE_SYSTEM_PROCESSOR}")
  if(_acs_p MATCHES "^(x86_64|AMD64|amd64)$")
    set(_acs_deb_arch amd64)
  elseif(_acs_p MATCHES "^(aarch64|arm64|ARM64)$")
    set(_acs_deb_arch arm64)
  elseif(_acs_p MATCHES "^arm")
    set(_acs_deb_arch armhf)
  elseif(_acs_p MATCHES "^(i[3-6]86|x86)$")
    set(_acs_deb_arch i386)
  else()
    set(_acs_deb_arch "${_acs_p}")
  endif()
endif()

# ---------------------------------------------------------------------------- components
set(ACS_DEB_TASK acs-task)
set(ACS_DEB_SIM acs-sim)
set(ACS_DEB_DEVEL libacs-dev)
set(_acs_components devel)
if(TARGET acs_task)
  list(APPEND _acs_components task)
endif()
if(TARGET acs_sim)
  list(APPEND _acs_components sim)
endif()

# Apache-2.0 section 4(a): every package carries the licence (Debian policy 12.5: as
# /usr/share/doc/<package>/copyright).
foreach(_c IN LISTS _acs_components)
  string(TOUPPER "${_c}" _C)
  install(FILES ${PROJECT_SOURCE_DIR}/LICENSE
          DESTINATION ${CMAKE_INSTALL_DATADIR}/doc/${ACS_DEB_${_C}} RENAME copyright
          COMPONENT ${_c})
endforeach()

# The maintainer scripts and conffiles of acs-task.
set(ACS_USER acs)
set(ACS_UNIT acs-task.service)
set(ACS_SYSUSERS /usr/lib/sysusers.d/acs.conf)
set(_acs_deb_dir "${PROJECT_BINARY_DIR}/debian/${ACS_DEB_TASK}")
foreach(_f postinst prerm postrm conffiles)
  configure_file(${CMAKE_CURRENT_LIST_DIR}/acs-task.${_f}.in ${_acs_deb_dir}/${_f} @ONLY)
endforeach()

# ---------------------------------------------------------------------------- CPack
set(CPACK_GENERATOR DEB)
set(CPACK_PACKAGE_NAME acs)
set(CPACK_PACKAGE_VENDOR "ACS")
set(CPACK_PACKAGE_VERSION "${PROJECT_VERSION}")
# CPackDeb prepends CPACK_PACKAGE_DESCRIPTION_SUMMARY to every package's description unless it
# is CPack's default text: each component's description below has its own synopsis line.
set(CPACK_PACKAGE_DESCRIPTION_SUMMARY "${CMAKE_PROJECT_NAME} built using CMake")
set(CPACK_PACKAGE_CONTACT "${ACS_DEB_MAINTAINER}")
set(CPACK_RESOURCE_FILE_LICENSE "${PROJECT_SOURCE_DIR}/LICENSE")
set(CPACK_PACKAGING_INSTALL_PREFIX /usr)
set(CPACK_STRIP_FILES TRUE)
set(CPACK_COMPONENTS_ALL ${_acs_components})
set(CPACK_DEB_COMPONENT_INSTALL ON)
set(CPACK_DEBIAN_FILE_NAME DEB-DEFAULT)  # <name>_<version>-<revision>_<arch>.deb
set(CPACK_DEBIAN_PACKAGE_VERSION "${PROJECT_VERSION}")
set(CPACK_DEBIAN_PACKAGE_RELEASE "${ACS_DEB_REVISION}")
set(CPACK_DEBIAN_PACKAGE_ARCHITECTURE "${_acs_deb_arch}")
set(CPACK_DEBIAN_PACKAGE_MAINTAINER "${ACS_DEB_MAINTAINER}")
set(CPACK_DEBIAN_PACKAGE_PRIORITY optional)
set(CPACK_DEBIAN_PACKAGE_SHLIBDEPS ON)
# Scripts 0755, conffiles 0644 in the control archive, whatever the umask of the build.
set(CPACK_DEBIAN_PACKAGE_CONTROL_STRICT_PERMISSION TRUE)
# cpack is not for sources here (git archive is); keep an accidental `make package_source`
# from packing build trees and the repository.
set(CPACK_SOURCE_IGNORE_FILES "/\\\\.git/" "/build[^/]*/" "/out/")

# acs-task
set(CPACK_DEBIAN_TASK_PACKAGE_NAME ${ACS_DEB_TASK})
set(CPACK_DEBIAN_TASK_PACKAGE_SECTION misc)
# The postinst creates the user with systemd-sysusers (systemd, systemd-standalone-sysusers)
# or adduser: dpkg-shlibdeps cannot see that.
set(CPACK_DEBIAN_TASK_PACKAGE_DEPENDS "adduser | systemd-sysusers")
set(CPACK_DEBIAN_TASK_PACKAGE_CONTROL_EXTRA
    "${_acs_deb_dir}/postinst;${_acs_deb_dir}/prerm;${_acs_deb_dir}/postrm;${_acs_deb_dir}/conffiles")
set(CPACK_COMPONENT_TASK_DESCRIPTION
"ACS attitude-control task (uniaxial pointing) over Cyclone DDS
acs_task points one body axis of a spacecraft at a target (a ground station or an
inertial direction) with the vector-motion model of Yefymenko and Kudermetov: it reads
sensor samples and publishes torque commands over Cyclone DDS, with health telemetry.
Ships the configuration /etc/acs/acs.toml, the DDS configuration /etc/acs/cyclonedds.xml
(its interface and peers are set in /etc/default/acs-task) and the systemd unit
acs-task.service, which is not enabled: start it deliberately with
systemctl enable --now acs-task.")

# acs-sim
set(CPACK_DEBIAN_SIM_PACKAGE_NAME ${ACS_DEB_SIM})
set(CPACK_DEBIAN_SIM_PACKAGE_SECTION science)
set(CPACK_DEBIAN_SIM_PACKAGE_RECOMMENDS "gnuplot-nox | gnuplot")  # the PNG plots
set(CPACK_DEBIAN_SIM_PACKAGE_SUGGESTS "${ACS_DEB_TASK}")        # --controller dds-*
set(CPACK_COMPONENT_SIM_DESCRIPTION
"Plant simulator for the ACS attitude controller
acs_sim runs a scenario (initial state, orbit, target, sensors, actuator, commands)
against the attitude controller, linked in or as acs_task over Cyclone DDS, and writes
telemetry, a summary and plots. The paper's examples and the ground-station pass
scenarios are in /usr/share/acs/scenarios, e.g.
acs_sim --scenario /usr/share/acs/scenarios/example1.toml")

# libacs-dev
set(CPACK_DEBIAN_DEVEL_PACKAGE_NAME ${ACS_DEB_DEVEL})
set(CPACK_DEBIAN_DEVEL_PACKAGE_SECTION libdevel)
set(CPACK_DEBIAN_DEVEL_PACKAGE_SHLIBDEPS OFF)  # static archives and headers only
set(_acs_dev_depends "libeigen3-dev (>= 3.4)")
if(TARGET acs_idl)
  string(APPEND _acs_dev_depends ", cyclonedds-dev (>= 0.10)")
endif()
set(CPACK_DEBIAN_DEVEL_PACKAGE_DEPENDS "${_acs_dev_depends}")
set(CPACK_COMPONENT_DEVEL_DESCRIPTION
"ACS attitude-control core: headers, static libraries, CMake package
The flight core of the ACS attitude controller (quaternions, the vector-motion model,
Theorems 1 and 2, guidance, limits, the Controller) as libacs_core.a, with
libacs_version.a and, for DDS, the generated types libacs_idl.a. CMake:
find_package(acs ${PROJECT_VERSION_MAJOR}.${PROJECT_VERSION_MINOR} REQUIRED [COMPONENTS idl]), then acs::core, acs::version,
acs::idl.")

include(CPack)
message(STATUS "Debian packages (cpack -G DEB): ${_acs_components} for ${_acs_deb_arch}")

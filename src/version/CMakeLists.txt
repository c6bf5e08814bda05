# SPDX-License-Identifier: Apache-2.0
# acs_version: see cmake/AcsVersion.cmake (which adds this directory).
set(_acs_version_cpp "${CMAKE_CURRENT_BINARY_DIR}/acs_version_info.cpp")

# Runs on every build (a custom target is always out of date); the .cpp changes only when the
# description does. BYPRODUCTS: the file is generated (no configure-time existence check) and,
# with Ninja, restat so an unchanged file does not trigger a recompile.
add_custom_target(acs_version_describe
  COMMAND "${CMAKE_COMMAND}"
          "-DACS_VERSION=${PROJECT_VERSION}"
          "-DACS_SOURCE_DIR=${PROJECT_SOURCE_DIR}"
          "-DACS_GIT=${ACS_VERSION_GIT}"
          "-DACS_TEMPLATE=${CMAKE_CURRENT_SOURCE_DIR}/version_info.cpp.in"
          "-DACS_OUTPUT=${_acs_version_cpp}"
          -P "${CMAKE_CURRENT_SOURCE_DIR}/generate.cmake"
  BYPRODUCTS "${_acs_version_cpp}"
  COMMENT "acs_version: git describe"
  VERBATIM)

add_library(acs_version STATIC "${_acs_version_cpp}")
add_library(acs::version ALIAS acs_version)
add_dependencies(acs_version acs_version_describe)
target_include_directories(acs_version PUBLIC
  $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
# Installed and exported as acs::version (cmake/AcsPackage.cmake).
set_target_properties(acs_version PROPERTIES EXPORT_NAME version)
# Flight code: the same rules as every target under src/ (src/CMakeLists.txt applies them to
# its own subdirectories; this one is added from the top level).
acs_apply_flight_flags(acs_version)

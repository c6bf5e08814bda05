# SPDX-License-Identifier: Apache-2.0
# DDS types: idlc generates C (acs.c / acs.h) into the build tree. Cyclone's idlc_generate
# gives an INTERFACE library whose sources would be compiled into every consumer; wrap them in
# one static library instead, so each type descriptor is defined once.
idlc_generate(TARGET acs_idl_generated FILES acs.idl DEFAULT_EXTENSIBILITY final)
get_target_property(_acs_idl_sources acs_idl_generated INTERFACE_SOURCES)
get_target_property(_acs_idl_includes acs_idl_generated INTERFACE_INCLUDE_DIRECTORIES)
add_library(acs_idl STATIC ${_acs_idl_sources})
add_dependencies(acs_idl acs_idl_generated_generate)
# acs.h: from the build tree here, from include/acs/idl when installed (cmake/AcsPackage.cmake).
target_include_directories(acs_idl PUBLIC "$<BUILD_INTERFACE:${_acs_idl_includes}>"
                                          $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}/acs/idl>)
set_target_properties(acs_idl PROPERTIES EXPORT_NAME idl)
target_link_libraries(acs_idl PUBLIC CycloneDDS::ddsc)
add_library(acs::idl ALIAS acs_idl)

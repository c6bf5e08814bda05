# SPDX-License-Identifier: Apache-2.0
# ACS task support: configuration (init-time parsing, toml++ header-only, no exceptions).
add_library(acs_task_config STATIC config.cpp)
add_library(acs::task_config ALIAS acs_task_config)
target_include_directories(acs_task_config PUBLIC ${PROJECT_SOURCE_DIR}/src)
target_link_libraries(acs_task_config PUBLIC acs::core)

# The executive and the bus seam's fixed-size memory implementation: no DDS, so the
# simulator's in-process runs, the unit tests and the fuzzers drive the real executive.
add_library(acs_task_exec STATIC executive.cpp sample_gate.cpp convert.cpp in_memory_bus.cpp parse.cpp
                          events.cpp log.cpp service_notify.cpp)
add_library(acs::task_exec ALIAS acs_task_exec)
target_include_directories(acs_task_exec PUBLIC ${PROJECT_SOURCE_DIR}/src)
target_link_libraries(acs_task_exec PUBLIC acs::core)

if(ACS_WITH_DDS)
  find_package(Threads REQUIRED)
  # DDS adapter and executive, shared by the task and the simulator's bridge.
  add_library(acs_task_dds STATIC dds_io.cpp dds_bus.cpp idl_convert.cpp health_publisher.cpp
                                  security.cpp)
  add_library(acs::task_dds ALIAS acs_task_dds)
  # DDS Security profile (docs/security.md): init-time checks of the certificates and
  # signed documents with libcrypto. Without it the secure profile reports "no support".
  find_package(OpenSSL COMPONENTS Crypto)
  if(OPENSSL_FOUND)
    target_link_libraries(acs_task_dds PUBLIC OpenSSL::Crypto)
    target_compile_definitions(acs_task_dds PRIVATE ACS_HAVE_OPENSSL=1)
  else()
    message(STATUS "OpenSSL (libcrypto) not found: acs_task and acs_sim without the DDS Security profile")
  endif()
  target_include_directories(acs_task_dds PUBLIC ${PROJECT_SOURCE_DIR}/src)
  target_link_libraries(acs_task_dds PUBLIC acs::core acs_task_config acs_task_exec acs::idl
                        CycloneDDS::ddsc Threads::Threads)

  add_executable(acs_task main.cpp)
  target_link_libraries(acs_task PRIVATE acs_task_dds acs::version)
endif()

# SPDX-License-Identifier: Apache-2.0
# DDS Security tests (docs/security.md): acs_task, acs_sim and a rogue publisher as real
# processes over Cyclone DDS on 127.0.0.1 with the secure profile. The fixture security_pki
# makes a fresh test PKI (config/security/make-pki.sh, tests/security/make-rogues.sh) in the
# build folder before them; no key is ever in the source tree.
find_package(OpenSSL COMPONENTS Crypto)
find_package(nlohmann_json 3.2)
if(NOT OPENSSL_FOUND OR NOT nlohmann_json_FOUND)
  message(STATUS "tests/security: OpenSSL or nlohmann_json missing, DDS Security tests not built")
  return()
endif()

add_executable(rogue_publisher rogue_publisher.cpp)
target_link_libraries(rogue_publisher PRIVATE acs::task_dds)
target_compile_options(rogue_publisher PRIVATE -Wall -Wextra)

set(ACS_PKI_DIR ${CMAKE_CURRENT_BINARY_DIR}/pki)
add_test(NAME SecurityPki.MakeTestPki
  COMMAND sh -c "rm -rf '${ACS_PKI_DIR}' && '${PROJECT_SOURCE_DIR}/config/security/make-pki.sh' '${ACS_PKI_DIR}' && '${CMAKE_CURRENT_SOURCE_DIR}/make-rogues.sh' '${ACS_PKI_DIR}'")
set_tests_properties(SecurityPki.MakeTestPki PROPERTIES FIXTURES_SETUP security_pki LABELS integration)

add_executable(test_security test_security.cpp ../support/process.cpp)
target_link_libraries(test_security PRIVATE acs::task_dds nlohmann_json::nlohmann_json
  GTest::gtest GTest::gtest_main)
target_compile_options(test_security PRIVATE -Wall -Wextra)
target_compile_definitions(test_security PRIVATE
  ACS_SOURCE_DIR="${PROJECT_SOURCE_DIR}" ACS_BINARY_DIR="${CMAKE_CURRENT_BINARY_DIR}"
  ACS_PKI_DIR="${ACS_PKI_DIR}" ACS_TASK_EXE="$<TARGET_FILE:acs_task>"
  ACS_SIM_EXE="$<TARGET_FILE:acs_sim>" ROGUE_EXE="$<TARGET_FILE:rogue_publisher>"
  ACS_CTL_EXE="$<TARGET_FILE:acs_ctl>")
add_dependencies(test_security acs_task acs_sim rogue_publisher acs_ctl)
gtest_discover_tests(test_security PROPERTIES LABELS integration FIXTURES_REQUIRED security_pki
  DISCOVERY_TIMEOUT 60)

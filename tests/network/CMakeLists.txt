# SPDX-License-Identifier: Apache-2.0
# The two-host test bed (issue 15): acs_task in a network namespace "board", acs_sim in a
# namespace "ground", one veth pair between them, faults on the link with nftables and tc
# (docs/network.md). ctest label "network"; each case is one test.
# Without network namespaces (not root, no ip netns) each case exits 77 with "skipped: no
# network namespaces (<reason>)", which ctest reports as skipped (SKIP_RETURN_CODE).
# Native builds with the simulator and DDS only: the cases run the host's acs_task and acs_sim.
if(NOT (ACS_BUILD_SIM AND ACS_WITH_DDS) OR CMAKE_CROSSCOMPILING OR NOT CMAKE_SYSTEM_NAME STREQUAL "Linux")
  return()
endif()

# The passive recorder of TorqueCommand and ControllerHealth (one in each namespace).
add_executable(net_tap net_tap.cpp)
target_link_libraries(net_tap PRIVATE acs::idl CycloneDDS::ddsc)
target_compile_options(net_tap PRIVATE -Wall -Wextra)

# python3 for the checks (standard library only): Debian's first, then the one on PATH.
find_program(ACS_NET_PYTHON3 NAMES python3 PATHS /usr/bin NO_DEFAULT_PATH)
if(NOT ACS_NET_PYTHON3)
  find_program(ACS_NET_PYTHON3 NAMES python3)
endif()

# cross_lockstep_unicast (issue 15 item 5): the aarch64 acs_task of the aarch64 preset under
# qemu-aarch64 in board against this build's acs_sim, then this build's acs_task. The cross
# build is not made here (it takes minutes): without it the test is skipped and says so;
# tests/cross/run.sh runs the case after its aarch64 build, tests/network/run.sh builds it.
set(ACS_NET_AARCH64_TASK "${PROJECT_SOURCE_DIR}/build/aarch64/src/task/acs_task" CACHE FILEPATH
  "The aarch64 acs_task of the network case cross_lockstep_unicast (the aarch64 preset's)")
set(_acs_net_cases
  rtt_veth_vs_loopback lockstep_loss10_both
  loss1_board_to_ground loss1_ground_to_board loss10_board_to_ground loss10_ground_to_board
  burst_both partition2_both partition10_both asymmetric_torques_blocked
  rate_limit_torques iface_restart_board delay_jitter_netem cross_lockstep_unicast)
set(_acs_net_ctl)
# secure_link (issue 15 item 5): the secure profile over the veth; needs the programs built
# with the DDS Security profile (libcrypto, src/task) and the operator console acs_ctl.
find_package(OpenSSL COMPONENTS Crypto QUIET)
if(OPENSSL_FOUND AND TARGET acs_ctl)
  list(APPEND _acs_net_cases secure_link)
  set(_acs_net_ctl --ctl $<TARGET_FILE:acs_ctl>)
else()
  message(STATUS "tests/network: OpenSSL or acs_ctl missing, case secure_link not registered")
endif()
foreach(_case IN LISTS _acs_net_cases)
  add_test(NAME Network.${_case}
    COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/case.sh ${_case}
            --task $<TARGET_FILE:acs_task> --sim $<TARGET_FILE:acs_sim>
            --tap $<TARGET_FILE:net_tap> --python "${ACS_NET_PYTHON3}"
            --task-aarch64 "${ACS_NET_AARCH64_TASK}" ${_acs_net_ctl}
            --out ${CMAKE_CURRENT_BINARY_DIR}/cases)
  set_tests_properties(Network.${_case} PROPERTIES LABELS network TIMEOUT 300
    SKIP_RETURN_CODE 77)
endforeach()
# 2 × 15 001 lockstep round trips each, both cores busy: not beside the real-time cases.
foreach(_case IN ITEMS cross_lockstep_unicast secure_link)
  if(_case IN_LIST _acs_net_cases)
    set_tests_properties(Network.${_case} PROPERTIES RUN_SERIAL TRUE)
  endif()
endforeach()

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

set(_acs_net_cases
  rtt_veth_vs_loopback lockstep_loss10_both
  loss1_board_to_ground loss1_ground_to_board loss10_board_to_ground loss10_ground_to_board
  burst_both partition2_both partition10_both asymmetric_torques_blocked
  rate_limit_torques iface_restart_board delay_jitter_netem)
foreach(_case IN LISTS _acs_net_cases)
  add_test(NAME Network.${_case}
    COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/case.sh ${_case}
            --task $<TARGET_FILE:acs_task> --sim $<TARGET_FILE:acs_sim>
            --tap $<TARGET_FILE:net_tap> --python "${ACS_NET_PYTHON3}"
            --out ${CMAKE_CURRENT_BINARY_DIR}/cases)
  set_tests_properties(Network.${_case} PROPERTIES LABELS network TIMEOUT 300
    SKIP_RETURN_CODE 77)
endforeach()

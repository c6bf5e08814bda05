# SPDX-License-Identifier: Apache-2.0
# Trajectory pins (issue 13): Example 1 and 2 flown by the project (acs_sim, the controller in
# process) against an independent reference written in another form (numpy, inertial-frame
# RK4: vector_motion_reference.py); check_pins.py compares Ψ and the torque at the pin times.
# Needs python3 with numpy (tests/install-deps.sh installs python3-numpy): Debian's
# /usr/bin/python3 first, then the python3 on PATH.
if(NOT ACS_PYTHON3_NUMPY)
  find_program(_acs_path_python3 python3)
  foreach(_cand IN ITEMS /usr/bin/python3 ${_acs_path_python3})
    if(EXISTS "${_cand}")
      execute_process(COMMAND "${_cand}" -c "import numpy" RESULT_VARIABLE _rc
                      OUTPUT_QUIET ERROR_QUIET)
      if(_rc EQUAL 0)
        set(ACS_PYTHON3_NUMPY "${_cand}" CACHE FILEPATH
            "python3 with numpy, for the trajectory pins (tests/reference)" FORCE)
        break()
      endif()
    endif()
  endforeach()
endif()

foreach(_example IN ITEMS example1 example2)
  if(ACS_PYTHON3_NUMPY)
    add_test(NAME reference_pins_${_example}
      COMMAND ${ACS_PYTHON3_NUMPY} ${CMAKE_CURRENT_SOURCE_DIR}/check_pins.py
              --sim $<TARGET_FILE:acs_sim> --source-dir ${PROJECT_SOURCE_DIR}
              --work-dir ${CMAKE_CURRENT_BINARY_DIR}/pins --example ${_example})
  else()
    # Not skipped: a missing interpreter is a failure that says what to install.
    add_test(NAME reference_pins_${_example}
      COMMAND sh -c "echo 'no python3 with numpy: run tests/install-deps.sh (python3-numpy)' >&2; exit 1")
  endif()
  set_tests_properties(reference_pins_${_example} PROPERTIES LABELS scenario TIMEOUT 600)
endforeach()

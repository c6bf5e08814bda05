# SPDX-License-Identifier: Apache-2.0
# ctest script: regenerates a configuration reference and compares it with the committed one.
#   cmake -DCOMMAND="prog;args" -DDOC=docs/x.md -DOUT=build/x.md -DREGEN="how to regenerate" -P check_reference.cmake
execute_process(COMMAND ${COMMAND} OUTPUT_FILE ${OUT} RESULT_VARIABLE _rc)
if(NOT _rc EQUAL 0)
  message(FATAL_ERROR "${COMMAND} failed (${_rc})")
endif()
execute_process(COMMAND ${CMAKE_COMMAND} -E compare_files ${DOC} ${OUT} RESULT_VARIABLE _diff)
if(NOT _diff EQUAL 0)
  execute_process(COMMAND diff -u ${DOC} ${OUT} OUTPUT_VARIABLE _d ERROR_QUIET)
  message(FATAL_ERROR "${DOC} is out of sync with the loader's table (generated: ${OUT}).\n"
                      "Regenerate it with:\n  ${REGEN}\n"
                      "and commit it. Differences (committed -> generated):\n${_d}")
endif()

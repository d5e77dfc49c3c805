# SPDX-License-Identifier: BSD-3-Clause
# cmake -DEXE=program -DINPUT=file -P run_stdin.cmake: run EXE with INPUT on
# standard input; fail when it exits non-zero.
execute_process(COMMAND ${EXE} INPUT_FILE ${INPUT} RESULT_VARIABLE rc)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "${EXE} < ${INPUT}: exit ${rc}")
endif()

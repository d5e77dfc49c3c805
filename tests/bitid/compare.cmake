# SPDX-License-Identifier: BSD-3-Clause
# Runs BITID and compares its "bitid total" line with the one in EXPECTED.
execute_process(COMMAND ${BITID} OUTPUT_VARIABLE out RESULT_VARIABLE rc)
message("${out}")
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "bitid exited with ${rc}")
endif()
file(STRINGS ${EXPECTED} expected REGEX "^bitid total ")
string(REGEX MATCH "bitid total [0-9a-f]+" got "${out}")
if(NOT got STREQUAL expected)
  message(FATAL_ERROR "results changed: got '${got}', expected '${expected}' (tests/bitid/expected.txt)")
endif()

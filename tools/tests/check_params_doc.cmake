# SPDX-License-Identifier: BSD-3-Clause
# docs/parameters.md must be exactly the output of `epipolar params --markdown`
# (regenerate it with that command when a parameter table changes).
#   cmake -DEXE=<epipolar> -DDOC=docs/parameters.md -DOUT=<scratch file> -P check_params_doc.cmake
execute_process(COMMAND ${EXE} params --markdown OUTPUT_FILE ${OUT} RESULT_VARIABLE rc)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "epipolar params --markdown failed: ${rc}")
endif()
execute_process(COMMAND ${CMAKE_COMMAND} -E compare_files ${OUT} ${DOC} RESULT_VARIABLE differ)
if(differ)
  message(FATAL_ERROR "${DOC} differs from `epipolar params --markdown` (${OUT}); regenerate it:\n"
                      "  epipolar params --markdown > docs/parameters.md")
endif()

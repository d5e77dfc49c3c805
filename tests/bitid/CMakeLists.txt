# SPDX-License-Identifier: BSD-3-Clause
# Bit-identity fingerprint (bitid.c): the ctest `bitid` compares the printed
# total with expected.txt. Run build/tests/bitid/bitid to see every section.
add_executable(bitid bitid.c)
target_compile_options(bitid PRIVATE ${EPI_WARNINGS})
target_link_libraries(bitid PRIVATE epipolar epi_test_support m)
add_test(NAME bitid
  COMMAND ${CMAKE_COMMAND} -DBITID=$<TARGET_FILE:bitid> -DEXPECTED=${CMAKE_CURRENT_SOURCE_DIR}/expected.txt
          -P ${CMAKE_CURRENT_SOURCE_DIR}/compare.cmake)
set_tests_properties(bitid PROPERTIES TIMEOUT 120)

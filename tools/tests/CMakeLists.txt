# SPDX-License-Identifier: BSD-3-Clause
# Tests of the epipolar tool: the input readers on byte buffers (Check), and
# the executable itself (cli_tests.py, one ctest per test function). Tests
# that use ../shared/data skip (exit 77) when it is absent.
pkg_check_modules(EPI_CLI_CHECK REQUIRED IMPORTED_TARGET check)
if(NOT DEFINED EPI_SHARED_DATA)
  set(EPI_SHARED_DATA "${PROJECT_SOURCE_DIR}/../shared/data" CACHE PATH "VGG data used by the tests")
endif()

add_executable(check_cli_readers check_readers.c)
target_compile_options(check_cli_readers PRIVATE ${EPI_WARNINGS})
target_link_libraries(check_cli_readers PRIVATE epi_io PkgConfig::EPI_CLI_CHECK m)
add_test(NAME cli_readers COMMAND check_cli_readers)
set_tests_properties(cli_readers PROPERTIES LABELS cli)

# docs/parameters.md is the output of `epipolar params --markdown`
add_test(NAME cli_params_doc
  COMMAND ${CMAKE_COMMAND} -DEXE=$<TARGET_FILE:epipolar_cli> -DDOC=${PROJECT_SOURCE_DIR}/docs/parameters.md
          -DOUT=${CMAKE_CURRENT_BINARY_DIR}/parameters.md -P ${CMAKE_CURRENT_SOURCE_DIR}/check_params_doc.cmake)
set_tests_properties(cli_params_doc PROPERTIES LABELS cli)

find_package(Python3 COMPONENTS Interpreter)
if(NOT Python3_Interpreter_FOUND)
  message(STATUS "tools/tests: no python3, the CLI tests are not registered")
  return()
endif()
set(_cli_work ${CMAKE_CURRENT_BINARY_DIR}/work)
foreach(_t help_version usage_errors input_errors input_formats fundamental_json fundamental_text svg demo
           reconstruct vgg_synthetic vgg_merton robust_fundamental robust_usage robust_reconstruct
           robust_demo input_limits did_you_mean per_point embed_images cameras)
  add_test(NAME cli_${_t}
    COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/cli_tests.py
            --exe $<TARGET_FILE:epipolar_cli> --data ${EPI_SHARED_DATA} --workdir ${_cli_work} ${_t})
  set_tests_properties(cli_${_t} PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 300 LABELS cli)
endforeach()

# epipolar essential and epipolar homography: results and bad input
add_test(NAME cli_essential_homography
  COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/estimator_cli_tests.py
          --exe $<TARGET_FILE:epipolar_cli> --workdir ${_cli_work})
set_tests_properties(cli_essential_homography PROPERTIES TIMEOUT 120 LABELS cli)

# colmap-verify on synthetic and hostile COLMAP databases (needs libsqlite3)
if(SQLITE3_FOUND)
  add_test(NAME cli_colmap_verify
    COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/colmap_cli_tests.py
            --exe $<TARGET_FILE:epipolar_cli> --workdir ${_cli_work})
  set_tests_properties(cli_colmap_verify PROPERTIES TIMEOUT 300 LABELS cli)
endif()

# the progress line on a pseudo-terminal (stdin fed slowly: an input that takes > 1 s)
add_test(NAME cli_progress
  COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/progress_test.py --exe $<TARGET_FILE:epipolar_cli>)
set_tests_properties(cli_progress PROPERTIES TIMEOUT 60 LABELS cli)

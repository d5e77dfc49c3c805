# SPDX-License-Identifier: BSD-3-Clause
# C tests: one Check suite per module (check_<module>.c), linked against the
# shared library through its public header only. Tests that need
# ../shared/data exit 77 when it is absent (ctest reports them as skipped).
pkg_check_modules(CHECK REQUIRED IMPORTED_TARGET check)

set(EPI_SHARED_DATA "${PROJECT_SOURCE_DIR}/../shared/data" CACHE PATH "VGG data used by the tests")

add_library(epi_test_support STATIC
  support/synth.c
  support/planar.c
  support/calib_scene.c
  support/vgg_truth.c)
target_include_directories(epi_test_support PUBLIC support)
target_compile_options(epi_test_support PRIVATE ${EPI_WARNINGS})
target_link_libraries(epi_test_support PUBLIC epi_io m)

file(GLOB EPI_CHECK_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/check_*.c)
foreach(src IN LISTS EPI_CHECK_SOURCES)
  get_filename_component(name ${src} NAME_WE)
  add_executable(${name} ${src})
  target_compile_options(${name} PRIVATE ${EPI_WARNINGS})
  target_compile_definitions(${name} PRIVATE EPI_SHARED_DATA="${EPI_SHARED_DATA}")
  target_link_libraries(${name} PRIVATE epipolar epi_test_support PkgConfig::CHECK m)
  add_test(NAME ${name} COMMAND ${name})
  set_tests_properties(${name} PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 600)
endforeach()
# check_embedded's calls of every entry point (tests/embedded)
target_sources(check_embedded PRIVATE embedded/calls.c)
target_include_directories(check_embedded PRIVATE embedded)

# exported symbols = version script = EPI_API declarations
add_test(NAME symbols
  COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/symbols/check_symbols.sh
          $<TARGET_FILE:epipolar> ${PROJECT_SOURCE_DIR}/src/libepipolar.map ${PROJECT_SOURCE_DIR}/include/epipolar.h)

# a consumer built against an installed copy, with pkg-config and with find_package
add_test(NAME consumer
  COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/consumer/run.sh ${PROJECT_BINARY_DIR} ${CMAKE_CURRENT_SOURCE_DIR}/consumer
          ${CMAKE_CURRENT_BINARY_DIR}/consumer-work ${CMAKE_COMMAND})
set_tests_properties(consumer PROPERTIES TIMEOUT 300)

# reliability gates (bad-input matrix, allocation failure, threads, silence)
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/reliability/CMakeLists.txt)
  add_subdirectory(reliability)
endif()

# bit-identity fingerprint of the results (tests/bitid/bitid.c)
add_subdirectory(bitid)

# small LAPACK calls run in the calling thread, also with OpenBLAS (tests/lapack_threads)
add_subdirectory(lapack_threads)

# each function's @return in the header lists the statuses of its entry in
# the header's block "Statuses by function"
find_package(Python3 QUIET COMPONENTS Interpreter)
if(Python3_Interpreter_FOUND)
  add_test(NAME status_contract
    COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/status_contract.py ${PROJECT_SOURCE_DIR}/include/epipolar.h)
endif()
if(Python3_Interpreter_FOUND)
  # the "default X" of the header's parameter comments agree with the library (docs/parameters.md)
  add_test(NAME param_header_defaults
    COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/param_header_defaults.py
            ${PROJECT_SOURCE_DIR}/include/epipolar.h ${PROJECT_SOURCE_DIR}/docs/parameters.md)
endif()

# include/epipolar.h in every language mode (C89 ... C++17) with gcc, clang, g++, clang++, -Werror
add_test(NAME header_modes
  COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/header/check_modes.sh ${PROJECT_SOURCE_DIR}/include
          ${CMAKE_CURRENT_BINARY_DIR}/header-modes)
set_tests_properties(header_modes PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 300)

# stack budget (docs/embedded.md): the library compiled once more with the
# build's flags plus -fstack-usage and the call graph (gcc >= 10); every
# public entry point's worst chain of library frames must stay within
# EPI_STACK_BUDGET. Instrumented builds have other frames: not checked.
set(EPI_STACK_BUDGET 24576 CACHE STRING "Stack budget of every public entry point, bytes of library frames")
find_package(Python3 COMPONENTS Interpreter QUIET)
if(CMAKE_C_COMPILER_ID STREQUAL "GNU" AND CMAKE_C_COMPILER_VERSION VERSION_GREATER_EQUAL 10 AND Python3_FOUND
   AND NOT EPI_SANITIZE AND NOT CMAKE_C_FLAGS MATCHES "coverage|sanitize|fprofile")
  add_library(epi_stack_objects OBJECT ${EPI_SOURCES})
  epi_configure_library(epi_stack_objects) # the library's flags and definitions (EPI_HAVE_PTHREADS)
  target_compile_options(epi_stack_objects PRIVATE -Wvla -fstack-usage -fcallgraph-info=su)
  string(TOUPPER "${CMAKE_BUILD_TYPE}" _epi_bt)
  add_test(NAME stack_budget
    COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/stack/stack_report.py
            --header ${PROJECT_SOURCE_DIR}/include/epipolar.h --budget ${EPI_STACK_BUDGET}
            "--flags=${CMAKE_C_COMPILER_ID} ${CMAKE_C_COMPILER_VERSION} ${CMAKE_SYSTEM_PROCESSOR} ${CMAKE_C_FLAGS_${_epi_bt}}"
            ${CMAKE_CURRENT_BINARY_DIR}/CMakeFiles/epi_stack_objects.dir)
endif()

# cross builds run their tests under qemu-user (CMAKE_CROSSCOMPILING_EMULATOR),
# several times slower than native: the Check suites get a longer time limit
if(CMAKE_CROSSCOMPILING_EMULATOR)
  foreach(src IN LISTS EPI_CHECK_SOURCES)
    get_filename_component(name ${src} NAME_WE)
    set_tests_properties(${name} PROPERTIES TIMEOUT 3000)
  endforeach()
endif()

# SPDX-License-Identifier: BSD-3-Clause
# Which optional parts are built. Each EPI_BUILD_* option defaults to ON only
# in a top-level build; a part that is on but whose tools are missing is
# skipped with one line saying how to enable it, so that a machine with only
# a C compiler, CMake, pkg-config and LAPACKE builds and installs the library.
# The binding directories check their own tools (bindings/python,
# bindings/swig); the benchmarks and fuzz replay drivers need only the C
# compiler.
if(NOT EPI_TOP_LEVEL)
  set(_epi_off "")
  foreach(_opt EPI_BUILD_TESTS EPI_BUILD_BENCH EPI_BUILD_FUZZ EPI_BUILD_PYTHON EPI_BUILD_JAVA)
    if(NOT ${_opt})
      list(APPEND _epi_off ${_opt})
    endif()
  endforeach()
  if(_epi_off)
    list(JOIN _epi_off "=ON, -D" _epi_off)
    message(STATUS "libepipolar (sub-project): tests, benchmarks, fuzzers and bindings are off; enable with -D${_epi_off}=ON")
  endif()
endif()

if(EPI_BUILD_TESTS)
  pkg_check_modules(CHECK QUIET IMPORTED_TARGET check)
  if(NOT CHECK_FOUND)
    message(STATUS "Tests: skipped, Check not found by pkg-config (install it, Debian: check, and reconfigure; "
                   "-DEPI_BUILD_TESTS=OFF silences this)")
    set(EPI_BUILD_TESTS OFF)
  endif()
endif()

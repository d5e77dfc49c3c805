# SPDX-License-Identifier: BSD-3-Clause
# Python binding: ctest builds the cffi extension against this build tree,
# runs the pytest suite, and checks `pip install ./bindings/python` in a
# fresh virtual environment against an installed (staged) copy of the
# library. Everything is written under this directory's build folder; the
# test virtual environment (with cffi, numpy, pytest, OpenCV from PyPI) is
# created once and reused while its requirements stay the same.

# Debian's interpreter by default: .ci/deps.sh installs python3, python3-venv
# and python3-dev for exactly this one, so a fresh CI machine has its venv
# module and headers; a pyenv shim earlier on PATH may point anywhere.
set(EPI_PYTHON_EXECUTABLE "" CACHE FILEPATH
    "Python interpreter for the binding's tests (default /usr/bin/python3, else python3 on PATH)")
set(_epi_py_how "install python3, python3-venv and python3-dev (Debian), set EPI_PYTHON_EXECUTABLE, or -DEPI_BUILD_PYTHON=OFF to silence this")
if(EPI_PYTHON_EXECUTABLE)
  set(_epi_py "${EPI_PYTHON_EXECUTABLE}")
elseif(CMAKE_DISABLE_FIND_PACKAGE_Python3)
  message(STATUS "Python binding tests: skipped (CMAKE_DISABLE_FIND_PACKAGE_Python3)")
  return()
elseif(EXISTS /usr/bin/python3)
  set(_epi_py /usr/bin/python3)
else()
  find_program(EPI_PYTHON_FOUND_EXECUTABLE NAMES python3 python)
  if(NOT EPI_PYTHON_FOUND_EXECUTABLE)
    message(STATUS "Python binding tests: skipped, no python3 (${_epi_py_how})")
    return()
  endif()
  set(_epi_py "${EPI_PYTHON_FOUND_EXECUTABLE}")
endif()

execute_process(
  COMMAND "${_epi_py}" -c "import ensurepip, os, sys, sysconfig, venv; h = os.path.join(sysconfig.get_paths()['include'], 'Python.h'); sys.exit(0 if os.path.exists(h) else 3)"
  RESULT_VARIABLE _epi_py_ok OUTPUT_QUIET ERROR_QUIET)
if(NOT _epi_py_ok EQUAL 0)
  message(STATUS "Python binding tests: skipped, ${_epi_py} lacks the venv module or its C headers (${_epi_py_how})")
  return()
endif()
message(STATUS "Python binding tests use ${_epi_py}")

set(_src ${CMAKE_CURRENT_SOURCE_DIR})
set(_work ${CMAKE_CURRENT_BINARY_DIR})

# the build tree as a pkg-config package (see docs/python.md)
configure_file(libepipolar-uninstalled.pc.in ${_work}/libepipolar-uninstalled.pc.gen @ONLY)
file(GENERATE OUTPUT ${_work}/pkgconfig/libepipolar-uninstalled.pc INPUT ${_work}/libepipolar-uninstalled.pc.gen)

set(_driver "${_epi_py}" ${_src}/ctest_driver.py --src ${_src} --work ${_work} --python "${_epi_py}")

add_test(NAME python_venv COMMAND ${_driver} venv)
set_tests_properties(python_venv PROPERTIES FIXTURES_SETUP epi_py_venv TIMEOUT 1500 LABELS python)

add_test(NAME python_build COMMAND ${_driver} build --pkgconfig ${_work}/pkgconfig)
set_tests_properties(python_build PROPERTIES
  FIXTURES_REQUIRED epi_py_venv FIXTURES_SETUP epi_py_pkg TIMEOUT 600 LABELS python)

add_test(NAME python_pytest COMMAND ${_driver} pytest --header ${PROJECT_SOURCE_DIR}/include/epipolar.h -- -m "not dask")
set_tests_properties(python_pytest PROPERTIES
  FIXTURES_REQUIRED epi_py_pkg TIMEOUT 900 LABELS python)

# epipolar.dask on a real LocalCluster (scheduler and 2 worker processes on 127.0.0.1)
add_test(NAME python_dask COMMAND ${_driver} pytest --header ${PROJECT_SOURCE_DIR}/include/epipolar.h -- -m dask)
set_tests_properties(python_dask PROPERTIES
  FIXTURES_REQUIRED epi_py_pkg TIMEOUT 300 LABELS python)

# COLMAP end to end (bench/python/colmap_e2e.py --check): skipped (77) unless
# pycolmap is in the test environment and the Merton College I images exist;
# .ci/colmap.sh runs it with pycolmap from the package index
add_test(NAME python_colmap_e2e COMMAND ${_driver} run-script ${PROJECT_SOURCE_DIR}/bench/python/colmap_e2e.py
         --images ${PROJECT_SOURCE_DIR}/../shared/data/merton_college_1/images --max-features 2048 --check)
set_tests_properties(python_colmap_e2e PROPERTIES
  FIXTURES_REQUIRED epi_py_pkg TIMEOUT 600 SKIP_RETURN_CODE 77 LABELS python)

add_test(NAME python_installed
  COMMAND ${_driver} installed --build ${PROJECT_BINARY_DIR} --cmake ${CMAKE_COMMAND})
set_tests_properties(python_installed PROPERTIES
  FIXTURES_REQUIRED epi_py_venv TIMEOUT 1500 LABELS python)

# the runnable Python examples (examples/python/*.py), one ctest each
file(GLOB _epi_py_examples CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/examples/python/*.py)
foreach(_ex ${_epi_py_examples})
  get_filename_component(_name ${_ex} NAME_WE)
  add_test(NAME example_python_${_name} COMMAND ${_driver} run-script ${_ex})
  set_tests_properties(example_python_${_name} PROPERTIES FIXTURES_REQUIRED epi_py_pkg TIMEOUT 300 LABELS examples)
endforeach()

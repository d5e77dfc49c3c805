# SPDX-License-Identifier: BSD-3-Clause
# epi_bench_opencv(TARGET OPTION LABEL SOURCES...): a benchmark that compares
# with OpenCV in the same process when libopencv-dev (pkg-config opencv4) and
# a C++ compiler are found. OPTION (default ON) turns the comparison off;
# C++ is enabled for the SOURCES alone, compiled with -Wall -Wextra (and
# -Werror with EPI_WERROR), and the target gets EPI_BENCH_OPENCV=1. A macro,
# not a function: enable_language must run in the directory's scope.
macro(epi_bench_opencv _ebo_target _ebo_option _ebo_label)
  option(${_ebo_option} "Compare with OpenCV in ${_ebo_label} when OpenCV is found" ON)
  if(${_ebo_option})
    pkg_check_modules(EPI_CV_${_ebo_target} QUIET IMPORTED_TARGET opencv4)
    if(EPI_CV_${_ebo_target}_FOUND)
      include(CheckLanguage)
      check_language(CXX)
    endif()
    if(EPI_CV_${_ebo_target}_FOUND AND CMAKE_CXX_COMPILER)
      enable_language(CXX)
      target_sources(${_ebo_target} PRIVATE ${ARGN})
      set(_ebo_cxx_warnings -Wall -Wextra)
      if(EPI_WERROR)
        list(APPEND _ebo_cxx_warnings -Werror)
      endif()
      set_source_files_properties(${ARGN} PROPERTIES COMPILE_OPTIONS "${_ebo_cxx_warnings}")
      target_compile_definitions(${_ebo_target} PRIVATE EPI_BENCH_OPENCV=1)
      target_link_libraries(${_ebo_target} PRIVATE PkgConfig::EPI_CV_${_ebo_target})
      message(STATUS "${_ebo_label}: comparing with OpenCV ${EPI_CV_${_ebo_target}_VERSION}")
    else()
      message(STATUS "${_ebo_label}: OpenCV not found, no comparison")
    endif()
  endif()
endmacro()

# SPDX-License-Identifier: BSD-3-Clause
# bench/calibrated: the essential-matrix estimator (epi_emat) against the
# calibrated KCR bound and OpenCV's findEssentialMat + recoverPose (RANSAC
# and USAC_MAGSAC, C++ in the same process) on synthetic scenes; poselib.py
# runs PoseLib and epipolar.find_essential on the data it saves
# (docs/calibrated.md). Built with EPI_BUILD_BENCH, never run as a test.
if(NOT EPI_BUILD_BENCH)
  return()
endif()

add_executable(epi_bench_calibrated calibrated.c)
target_compile_options(epi_bench_calibrated PRIVATE "$<$<COMPILE_LANGUAGE:C>:${EPI_WARNINGS}>")
target_link_libraries(epi_bench_calibrated PRIVATE epipolar m)
set_target_properties(epi_bench_calibrated PROPERTIES OUTPUT_NAME calibrated)

option(EPI_BENCH_CALIBRATED_OPENCV "Compare with OpenCV in bench/calibrated when OpenCV is found" ON)
if(EPI_BENCH_CALIBRATED_OPENCV)
  pkg_check_modules(EPI_CAL_OPENCV QUIET IMPORTED_TARGET opencv4)
  if(EPI_CAL_OPENCV_FOUND)
    include(CheckLanguage)
    check_language(CXX)
  endif()
  if(EPI_CAL_OPENCV_FOUND AND CMAKE_CXX_COMPILER)
    enable_language(CXX)
    target_sources(epi_bench_calibrated PRIVATE opencv_calibrated.cpp)
    set(_epi_cal_cxx_warnings -Wall -Wextra)
    if(EPI_WERROR)
      list(APPEND _epi_cal_cxx_warnings -Werror)
    endif()
    set_source_files_properties(opencv_calibrated.cpp PROPERTIES COMPILE_OPTIONS "${_epi_cal_cxx_warnings}")
    target_compile_definitions(epi_bench_calibrated PRIVATE EPI_BENCH_OPENCV=1)
    target_link_libraries(epi_bench_calibrated PRIVATE PkgConfig::EPI_CAL_OPENCV)
    message(STATUS "bench/calibrated: comparing with OpenCV ${EPI_CAL_OPENCV_VERSION}")
  else()
    message(STATUS "bench/calibrated: OpenCV not found, no comparison")
  endif()
endif()

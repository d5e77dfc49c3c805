# SPDX-License-Identifier: BSD-3-Clause
# bench/homography: H against the KCR bound, OpenCV and PoseLib; pose from
# planar scenes and pure rotations (docs/homography.md). Built with
# EPI_BUILD_BENCH, never run as a test; public API of the shared library,
# the scenes of tests/support.
if(NOT EPI_BUILD_BENCH)
  return()
endif()

add_executable(epi_bench_homography homography.c ${PROJECT_SOURCE_DIR}/tests/support/synth.c
                                    ${PROJECT_SOURCE_DIR}/tests/support/planar.c)
target_include_directories(epi_bench_homography PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}
                                                         ${PROJECT_SOURCE_DIR}/tests/support)
target_compile_options(epi_bench_homography PRIVATE "$<$<COMPILE_LANGUAGE:C>:${EPI_WARNINGS}>")
target_link_libraries(epi_bench_homography PRIVATE epipolar m)
set_target_properties(epi_bench_homography PROPERTIES OUTPUT_NAME homography)

# OpenCV (libopencv-dev) in the same process when it is installed.
option(EPI_BENCH_HOMOGRAPHY_OPENCV "Compare with OpenCV in bench/homography when OpenCV is found" ON)
if(EPI_BENCH_HOMOGRAPHY_OPENCV)
  pkg_check_modules(EPI_HB_OPENCV QUIET IMPORTED_TARGET opencv4)
  if(EPI_HB_OPENCV_FOUND)
    include(CheckLanguage)
    check_language(CXX)
  endif()
  if(EPI_HB_OPENCV_FOUND AND CMAKE_CXX_COMPILER)
    enable_language(CXX)
    target_sources(epi_bench_homography PRIVATE opencv_h.cpp)
    set(_epi_hb_cxx_warnings -Wall -Wextra)
    if(EPI_WERROR)
      list(APPEND _epi_hb_cxx_warnings -Werror)
    endif()
    set_source_files_properties(opencv_h.cpp PROPERTIES COMPILE_OPTIONS "${_epi_hb_cxx_warnings}")
    target_compile_definitions(epi_bench_homography PRIVATE EPI_BENCH_OPENCV=1)
    target_link_libraries(epi_bench_homography PRIVATE PkgConfig::EPI_HB_OPENCV)
    message(STATUS "bench/homography: comparing with OpenCV ${EPI_HB_OPENCV_VERSION}")
  else()
    message(STATUS "bench/homography: OpenCV not found, no comparison")
  endif()
endif()

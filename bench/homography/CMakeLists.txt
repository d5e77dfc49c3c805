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
epi_bench_opencv(epi_bench_homography EPI_BENCH_HOMOGRAPHY_OPENCV bench/homography opencv_h.cpp)

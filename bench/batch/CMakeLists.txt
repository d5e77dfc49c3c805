# SPDX-License-Identifier: BSD-3-Clause
# bench/batch: throughput of many pairs (docs/scale.md). Built with
# EPI_BUILD_BENCH, never run as a test. Public API of the shared library,
# the scenes of bench/robust, and OpenCV (libopencv-dev) when installed.
set(_rb ${PROJECT_SOURCE_DIR}/bench/robust)
add_executable(epi_bench_batch batch.c ${_rb}/robust_scene.c)
target_include_directories(epi_bench_batch PRIVATE ${_rb})
target_compile_options(epi_bench_batch PRIVATE "$<$<COMPILE_LANGUAGE:C>:${EPI_WARNINGS}>")
target_link_libraries(epi_bench_batch PRIVATE epipolar m)
set_target_properties(epi_bench_batch PROPERTIES OUTPUT_NAME batch)

option(EPI_BENCH_BATCH_OPENCV "Compare with OpenCV in bench/batch when OpenCV is found" ON)
if(EPI_BENCH_BATCH_OPENCV)
  pkg_check_modules(EPI_BB_OPENCV QUIET IMPORTED_TARGET opencv4)
  if(EPI_BB_OPENCV_FOUND)
    include(CheckLanguage)
    check_language(CXX)
  endif()
  if(EPI_BB_OPENCV_FOUND AND CMAKE_CXX_COMPILER)
    enable_language(CXX)
    target_sources(epi_bench_batch PRIVATE ${_rb}/opencv_robust.cpp)
    set(_epi_bb_cxx_warnings -Wall -Wextra)
    if(EPI_WERROR)
      list(APPEND _epi_bb_cxx_warnings -Werror)
    endif()
    set_source_files_properties(${_rb}/opencv_robust.cpp TARGET_DIRECTORY epi_bench_batch PROPERTIES
                                COMPILE_OPTIONS "${_epi_bb_cxx_warnings}")
    target_compile_definitions(epi_bench_batch PRIVATE EPI_BENCH_OPENCV=1)
    target_link_libraries(epi_bench_batch PRIVATE PkgConfig::EPI_BB_OPENCV)
  endif()
endif()

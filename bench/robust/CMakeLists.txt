# SPDX-License-Identifier: BSD-3-Clause
# bench/robust: robust estimation against the KCR bound and OpenCV
# (docs/robust.md). Built with EPI_BUILD_BENCH, never run as a test. Public
# API of the shared library only, plus the VGG reader of tools/io.
if(NOT EPI_BUILD_BENCH)
  return()
endif()

find_package(Threads REQUIRED)
if(NOT DEFINED EPI_SHARED_DATA)
  set(EPI_SHARED_DATA "${PROJECT_SOURCE_DIR}/../shared/data")
endif()

add_executable(epi_bench_robust robust.c robust_scene.c)
target_include_directories(epi_bench_robust PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_compile_options(epi_bench_robust PRIVATE "$<$<COMPILE_LANGUAGE:C>:${EPI_WARNINGS}>")
target_compile_definitions(epi_bench_robust PRIVATE EPI_SHARED_DATA="${EPI_SHARED_DATA}")
target_link_libraries(epi_bench_robust PRIVATE epipolar epi_io Threads::Threads m)
set_target_properties(epi_bench_robust PROPERTIES OUTPUT_NAME robust)

# OpenCV (libopencv-dev) in the same process when it is installed; CI does
# not install it and builds the rest. C++ only for this one file.
option(EPI_BENCH_ROBUST_OPENCV "Compare with OpenCV in bench/robust when OpenCV is found" ON)
if(EPI_BENCH_ROBUST_OPENCV)
  pkg_check_modules(EPI_RB_OPENCV QUIET IMPORTED_TARGET opencv4)
  if(EPI_RB_OPENCV_FOUND)
    include(CheckLanguage)
    check_language(CXX)
  endif()
  if(EPI_RB_OPENCV_FOUND AND CMAKE_CXX_COMPILER)
    enable_language(CXX)
    target_sources(epi_bench_robust PRIVATE opencv_robust.cpp)
    set(_epi_rb_cxx_warnings -Wall -Wextra)
    if(EPI_WERROR)
      list(APPEND _epi_rb_cxx_warnings -Werror)
    endif()
    set_source_files_properties(opencv_robust.cpp PROPERTIES COMPILE_OPTIONS "${_epi_rb_cxx_warnings}")
    target_compile_definitions(epi_bench_robust PRIVATE EPI_BENCH_OPENCV=1)
    target_link_libraries(epi_bench_robust PRIVATE PkgConfig::EPI_RB_OPENCV)
    message(STATUS "bench/robust: comparing with OpenCV ${EPI_RB_OPENCV_VERSION}")
  else()
    message(STATUS "bench/robust: OpenCV not found, no comparison")
  endif()
endif()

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

add_executable(epi_bench_robust robust.c robust_scene.c ${PROJECT_SOURCE_DIR}/tests/support/synth.c)
target_include_directories(epi_bench_robust PRIVATE ${CMAKE_CURRENT_SOURCE_DIR} ${PROJECT_SOURCE_DIR}/tests/support)
target_compile_options(epi_bench_robust PRIVATE "$<$<COMPILE_LANGUAGE:C>:${EPI_WARNINGS}>")
target_compile_definitions(epi_bench_robust PRIVATE EPI_SHARED_DATA="${EPI_SHARED_DATA}")
target_link_libraries(epi_bench_robust PRIVATE epipolar epi_io Threads::Threads m)
set_target_properties(epi_bench_robust PROPERTIES OUTPUT_NAME robust)

# OpenCV (libopencv-dev) in the same process when it is installed; CI does
# not install it and builds the rest. C++ only for this one file.
epi_bench_opencv(epi_bench_robust EPI_BENCH_ROBUST_OPENCV bench/robust opencv_robust.cpp)

# SPDX-License-Identifier: BSD-3-Clause
# bench/batch: throughput of many pairs (docs/scale.md). Built with
# EPI_BUILD_BENCH, never run as a test. Public API of the shared library,
# the scenes of bench/robust, and OpenCV (libopencv-dev) when installed.
set(_rb ${PROJECT_SOURCE_DIR}/bench/robust)
add_executable(epi_bench_batch batch.c ${_rb}/robust_scene.c ${PROJECT_SOURCE_DIR}/tests/support/synth.c)
target_include_directories(epi_bench_batch PRIVATE ${_rb} ${PROJECT_SOURCE_DIR}/tests/support)
target_compile_options(epi_bench_batch PRIVATE "$<$<COMPILE_LANGUAGE:C>:${EPI_WARNINGS}>")
target_link_libraries(epi_bench_batch PRIVATE epipolar m)
set_target_properties(epi_bench_batch PROPERTIES OUTPUT_NAME batch)

epi_bench_opencv(epi_bench_batch EPI_BENCH_BATCH_OPENCV bench/batch ${_rb}/opencv_robust.cpp)

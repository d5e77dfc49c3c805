# SPDX-License-Identifier: BSD-3-Clause
# bench/focal: focal lengths from two views, closed forms, joint maximum
# likelihood and AUTO's model selection, on synthetic scenes and the VGG
# pairs (docs/reconstruction.md); run_poselib.py runs PoseLib's focal
# methods on the pairs focal --save writes. Built with EPI_BUILD_BENCH,
# never run as a test. Public API only, plus the VGG reader of tools/io.
if(NOT DEFINED EPI_SHARED_DATA)
  set(EPI_SHARED_DATA "${PROJECT_SOURCE_DIR}/../shared/data")
endif()
add_executable(epi_bench_focal focal.c ${PROJECT_SOURCE_DIR}/tests/support/synth.c
                               ${PROJECT_SOURCE_DIR}/tests/support/vgg_truth.c)
target_include_directories(epi_bench_focal PRIVATE ${PROJECT_SOURCE_DIR}/tests/support)
target_compile_options(epi_bench_focal PRIVATE ${EPI_WARNINGS})
target_compile_definitions(epi_bench_focal PRIVATE EPI_SHARED_DATA="${EPI_SHARED_DATA}")
target_link_libraries(epi_bench_focal PRIVATE epipolar epi_io m)
set_target_properties(epi_bench_focal PROPERTIES OUTPUT_NAME focal)

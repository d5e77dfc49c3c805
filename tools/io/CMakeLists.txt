# SPDX-License-Identifier: BSD-3-Clause
# The readers of correspondence files (corr_text.c) and of the VGG data
# (vgg.c): one internal static library, compiled once for the CLI, its
# tests, the io fuzzer's replay, the test support and the benchmarks.
# Plain C on byte buffers and files; it does not use the library.
add_library(epi_io STATIC corr_text.c vgg.c)
target_include_directories(epi_io PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_compile_options(epi_io PRIVATE ${EPI_WARNINGS})
target_link_libraries(epi_io PUBLIC m)
set_target_properties(epi_io PROPERTIES POSITION_INDEPENDENT_CODE ON)

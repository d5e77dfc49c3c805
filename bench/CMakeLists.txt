# SPDX-License-Identifier: BSD-3-Clause
# Benchmarks (docs/benchmarks.md). Built with EPI_BUILD_BENCH, never run as
# tests. They use the public API of the shared library only. Scenes:
# paper_scene.h (accuracy, also used by tests/check_accuracy.c), scene.c
# (speed, any N); accuracy --synth uses tests/support/synth.c (plain C on the
# public conventions, its RNG is used for the noise).
if(NOT EPI_BUILD_BENCH)
  return()
endif()

set(EPI_BENCH_SYNTH ${PROJECT_SOURCE_DIR}/tests/support/synth.c)

# ---------------------------------------------------------------- accuracy
add_executable(epi_bench_accuracy accuracy.c ${EPI_BENCH_SYNTH})
target_include_directories(epi_bench_accuracy PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}
                                                       ${PROJECT_SOURCE_DIR}/tests/support)
target_compile_options(epi_bench_accuracy PRIVATE ${EPI_WARNINGS})
target_link_libraries(epi_bench_accuracy PRIVATE epipolar m)
set_target_properties(epi_bench_accuracy PROPERTIES OUTPUT_NAME accuracy)

# ---------------------------------------------------------------- speed
# speed interposes the LAPACKE entry points (to count the library's
# decompositions) and, unless a sanitizer owns malloc, the allocator (to
# measure the library's heap use). Both need the SHARED library: its calls
# then bind to the executable's definitions first (ELF interposition).
add_executable(epi_bench_speed speed.c speed_time.c speed_report.c speed_minimal.c scene.c lapack_count.c recon_dyn.c)
target_include_directories(epi_bench_speed PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_compile_options(epi_bench_speed PRIVATE "$<$<COMPILE_LANGUAGE:C>:${EPI_WARNINGS}>")
target_link_libraries(epi_bench_speed PRIVATE epipolar PkgConfig::LAPACKE ${CMAKE_DL_LIBS} m)
# ENABLE_EXPORTS: the wrappers go into the dynamic symbol table, so that the
# library's references resolve to them
set_target_properties(epi_bench_speed PROPERTIES OUTPUT_NAME speed ENABLE_EXPORTS ON)
if(NOT EPI_SANITIZE AND CMAKE_SYSTEM_NAME STREQUAL "Linux")
  target_sources(epi_bench_speed PRIVATE mem_count.c)
  target_compile_definitions(epi_bench_speed PRIVATE EPI_BENCH_MEMCOUNT=1)
endif()

# OpenCV's findFundamentalMat(FM_8POINT) in the same process: a
# benchmark-only dependency, used when libopencv-dev is installed. C++ is
# enabled only for this one file.
option(EPI_BENCH_OPENCV "Compare with OpenCV in bench/speed when OpenCV is found" ON)
if(EPI_BENCH_OPENCV)
  pkg_check_modules(EPI_OPENCV QUIET IMPORTED_TARGET opencv4)
  if(EPI_OPENCV_FOUND)
    include(CheckLanguage)
    check_language(CXX)
  endif()
  if(EPI_OPENCV_FOUND AND CMAKE_CXX_COMPILER)
    enable_language(CXX)
    target_sources(epi_bench_speed PRIVATE opencv_fm.cpp opencv_emat.cpp)
    set(_epi_cxx_warnings -Wall -Wextra)
    if(EPI_WERROR)
      list(APPEND _epi_cxx_warnings -Werror)
    endif()
    set_source_files_properties(opencv_fm.cpp opencv_emat.cpp PROPERTIES COMPILE_OPTIONS "${_epi_cxx_warnings}")
    target_compile_definitions(epi_bench_speed PRIVATE EPI_BENCH_OPENCV=1)
    target_link_libraries(epi_bench_speed PRIVATE PkgConfig::EPI_OPENCV)
    message(STATUS "bench/speed: comparing with OpenCV ${EPI_OPENCV_VERSION}")
  else()
    message(STATUS "bench/speed: OpenCV not found, no comparison")
  endif()
endif()

# many pairs in one call (bench/batch)
add_subdirectory(batch)

# focal lengths: closed forms, joint ML, AUTO's model selection (bench/focal)
add_subdirectory(focal)

# ---------------------------------------------------------------- breakdown
# the cost of each stage beside its floor: calls the library's internal
# kernels, so it links the static library and includes src/
add_executable(epi_bench_breakdown breakdown.c scene.c)
target_include_directories(epi_bench_breakdown PRIVATE ${CMAKE_CURRENT_SOURCE_DIR} ${PROJECT_SOURCE_DIR}/src)
target_compile_options(epi_bench_breakdown PRIVATE ${EPI_WARNINGS})
target_link_libraries(epi_bench_breakdown PRIVATE epipolar_static m)
set_target_properties(epi_bench_breakdown PROPERTIES OUTPUT_NAME breakdown)

# SPDX-License-Identifier: BSD-3-Clause
# The library's small LAPACK calls use no BLAS thread pool (lapack_threads.c):
# once with the LAPACK the build links, once with Debian's OpenBLAS pthreads
# build put first on the library path (skipped, 77, when it is not installed).
add_executable(lapack_threads lapack_threads.c)
target_compile_options(lapack_threads PRIVATE ${EPI_WARNINGS})
target_link_libraries(lapack_threads PRIVATE epipolar epi_test_support PkgConfig::LAPACKE ${CMAKE_DL_LIBS})
add_test(NAME lapack_threads COMMAND lapack_threads)
set(EPI_OPENBLAS_DIR "/usr/lib/${CMAKE_LIBRARY_ARCHITECTURE}/openblas-pthread" CACHE PATH
    "Directory of OpenBLAS's liblapack.so.3 for the test lapack_threads_openblas")
add_test(NAME lapack_threads_openblas COMMAND lapack_threads --expect-openblas)
# OPENBLAS_NUM_THREADS unset: OpenBLAS's default, one thread per core
set_tests_properties(lapack_threads_openblas PROPERTIES
  ENVIRONMENT_MODIFICATION "LD_LIBRARY_PATH=path_list_prepend:${EPI_OPENBLAS_DIR};OPENBLAS_NUM_THREADS=unset:;OMP_NUM_THREADS=unset:")
set_tests_properties(lapack_threads lapack_threads_openblas PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 120)

# SPDX-License-Identifier: BSD-3-Clause
# Reliability gates (docs/reliability.md):
#   rel_matrix_<row>   the bad-input matrix, one ctest per row, one Check test per cell (shared library)
#   rel_recon_<row>    the same for the reconstruction API
#   rel_matrix_batch   the same for epi_fmat_estimate_batch (offsets, worker counts, aliasing)
#   rel_cameras_<row>  the same for epi_recon_set_cameras and runs with cameras
#   rel_args           every pointer argument NULL, every input NaN/Inf, every output aliased
#   rel_limits         iteration caps: no method exceeds MAX_ITER; non-convergence is a warning
#   rel_threads        8 threads with their own handles = 1 thread, bit for bit (run under TSan in CI;
#                      rel_threads_tsan_control, TSan builds only, must detect a deliberate race)
#   rel_allocfail      the k-th allocation fails, for every k and every entry point (EPI_TESTING builds)
#   rel_internal       error paths of the internals (static library)
#   rel_lapack_silent  LAPACK's error handlers are never reached
#   rel_silence        libepipolar.so imports nothing that prints or exits, only alloc.c allocates,
#                      no writable static data (uninstrumented builds)
# tests/reliability/coverage.sh measures the branch coverage of src/ (not a ctest).
find_package(Threads REQUIRED)

set(EPI_REL_DIR ${CMAKE_CURRENT_SOURCE_DIR})

function(epi_rel_exe name)
  cmake_parse_arguments(A "STATIC" "" "SOURCES" ${ARGN})
  add_executable(${name} ${A_SOURCES})
  target_include_directories(${name} PRIVATE ${EPI_REL_DIR} ${PROJECT_SOURCE_DIR}/fuzz)
  target_compile_options(${name} PRIVATE ${EPI_WARNINGS})
  if(A_STATIC)
    target_include_directories(${name} PRIVATE ${PROJECT_SOURCE_DIR}/src)
    target_link_libraries(${name} PRIVATE epipolar_static PkgConfig::LAPACKE)
  else()
    target_link_libraries(${name} PRIVATE epipolar)
  endif()
  target_link_libraries(${name} PRIVATE epi_test_support PkgConfig::CHECK Threads::Threads m)
endfunction()

# one ctest per Check TCase: each row of the matrix shows up on its own
function(epi_rel_cases exe prefix)
  foreach(_case ${ARGN})
    add_test(NAME ${prefix}_${_case} COMMAND ${exe})
    set_tests_properties(${prefix}_${_case} PROPERTIES ENVIRONMENT "CK_RUN_CASE=${_case}" TIMEOUT 600
                         LABELS reliability)
  endforeach()
endfunction()

epi_rel_exe(check_rel_matrix SOURCES check_matrix.c)
epi_rel_cases(check_rel_matrix rel_matrix null count nonfinite degenerate scale duplicates aliasing overflow state
              robust params)

# the bad-input row of epi_fmat_estimate_batch
epi_rel_exe(check_rel_batch SOURCES check_batch_matrix.c)
epi_rel_cases(check_rel_batch rel_matrix batch)

if(EXISTS ${EPI_REL_DIR}/check_recon_matrix.c)
  epi_rel_exe(check_rel_recon SOURCES check_recon_matrix.c)
  epi_rel_cases(check_rel_recon rel_recon null count nonfinite degenerate state params blocks)
endif()

# epi_recon_set_cameras and runs with cameras
epi_rel_exe(check_rel_cameras SOURCES check_cameras_matrix.c)
epi_rel_cases(check_rel_cameras rel_cameras null nonfinite invalid data state)

foreach(_t limits threads args)
  epi_rel_exe(check_rel_${_t} SOURCES check_${_t}.c)
  add_test(NAME rel_${_t} COMMAND check_rel_${_t})
  set_tests_properties(rel_${_t} PROPERTIES TIMEOUT 900 LABELS reliability)
endforeach()

if(EPI_SANITIZE MATCHES "thread")
  add_test(NAME rel_threads_tsan_control COMMAND check_rel_threads --race-control)
  set_tests_properties(rel_threads_tsan_control PROPERTIES WILL_FAIL TRUE LABELS reliability)
endif()

epi_rel_exe(check_rel_internal STATIC SOURCES check_internal.c)
add_test(NAME rel_internal COMMAND check_rel_internal)
set_tests_properties(rel_internal PROPERTIES TIMEOUT 600 LABELS reliability
                     ENVIRONMENT "ASAN_OPTIONS=allocator_may_return_null=1:detect_leaks=1")

# The handlers are interposed by the test executable (exported symbols).
epi_rel_exe(check_rel_lapack_silent SOURCES check_lapack_silent.c)
target_link_libraries(check_rel_lapack_silent PRIVATE PkgConfig::LAPACKE)
set_target_properties(check_rel_lapack_silent PROPERTIES ENABLE_EXPORTS ON)
add_test(NAME rel_lapack_silent COMMAND check_rel_lapack_silent)
set_tests_properties(rel_lapack_silent PROPERTIES TIMEOUT 600 LABELS reliability)

if(EPI_TESTING)
  epi_rel_exe(check_rel_allocfail STATIC SOURCES check_allocfail.c)
  target_compile_definitions(check_rel_allocfail PRIVATE EPI_TESTING=1)
  add_test(NAME rel_allocfail COMMAND check_rel_allocfail)
  set_tests_properties(rel_allocfail PROPERTIES TIMEOUT 1200 LABELS reliability)
endif()

# Instrumented builds import the sanitizer / gcov runtimes: the check is
# for the library as shipped, so those builds skip it (exit 77).
set(_instrumented 0)
if(EPI_SANITIZE OR CMAKE_C_FLAGS MATCHES "coverage|sanitize|fprofile")
  set(_instrumented 1)
endif()
add_test(NAME rel_silence
  COMMAND sh ${EPI_REL_DIR}/silence.sh $<TARGET_FILE:epipolar> $<TARGET_FILE:epipolar_static>
          $<TARGET_FILE:check_rel_matrix> ${_instrumented} $<BOOL:${EPI_TESTING}>)
set_tests_properties(rel_silence PROPERTIES SKIP_RETURN_CODE 77 LABELS reliability)

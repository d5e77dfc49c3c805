# SPDX-License-Identifier: BSD-3-Clause
# Fuzz targets: one fuzz/<name>_fuzzer.c per input surface.
#
# Every build makes <name>_replay (the target + standalone_driver.c) and a
# ctest fuzz_replay_<name> that runs each file of fuzz/corpora/<name>/ once:
# with gcc this is how CI replays the corpora (seeds and regression inputs).
#
# With clang and -DEPI_FUZZ_ENGINE=libfuzzer it also makes <name>_fuzzer,
# linked with -fsanitize=fuzzer against a coverage-instrumented copy of the
# library; .ci/reliability.sh runs each for 60 s under ASan+UBSan
# (configure that build with -DEPI_SANITIZE=address,undefined).
if(NOT EPI_BUILD_FUZZ)
  return()
endif()

set(EPI_FUZZ_ENGINE "standalone" CACHE STRING "standalone (replay only) or libfuzzer (needs clang)")
set_property(CACHE EPI_FUZZ_ENGINE PROPERTY STRINGS standalone libfuzzer)

set(EPI_FUZZ_DIR ${CMAKE_CURRENT_SOURCE_DIR})
file(GLOB EPI_FUZZ_SOURCES CONFIGURE_DEPENDS ${EPI_FUZZ_DIR}/*_fuzzer.c)

# Libraries a target needs besides the library: the CLI's readers (epi_io,
# tools/io) for io; the libFuzzer build links a copy of them compiled with
# coverage instrumentation, since they are what that target explores.
set(EPI_FUZZ_EXTRA_io epi_io)

# the COLMAP database reader of colmap-verify needs libsqlite3
pkg_check_modules(EPI_FUZZ_SQLITE3 QUIET IMPORTED_TARGET sqlite3)
if(EPI_FUZZ_SQLITE3_FOUND)
  add_library(epi_fuzz_colmap_db STATIC ${PROJECT_SOURCE_DIR}/tools/io/colmap_db.c)
  target_include_directories(epi_fuzz_colmap_db PUBLIC ${PROJECT_SOURCE_DIR}/tools/io)
  target_compile_options(epi_fuzz_colmap_db PRIVATE ${EPI_WARNINGS})
  target_link_libraries(epi_fuzz_colmap_db PUBLIC PkgConfig::EPI_FUZZ_SQLITE3)
  if(EPI_FUZZ_ENGINE STREQUAL "libfuzzer")
    target_compile_options(epi_fuzz_colmap_db PRIVATE -fsanitize=fuzzer-no-link)
  endif()
  set(EPI_FUZZ_EXTRA_colmap_db epi_fuzz_colmap_db)
  set(EPI_FUZZ_LIBFUZZER_EXTRA_colmap_db epi_fuzz_colmap_db)
else()
  list(FILTER EPI_FUZZ_SOURCES EXCLUDE REGEX "colmap_db_fuzzer\\.c$")
endif()

if(EPI_FUZZ_ENGINE STREQUAL "libfuzzer")
  if(NOT CMAKE_C_COMPILER_ID MATCHES "Clang")
    message(FATAL_ERROR "EPI_FUZZ_ENGINE=libfuzzer needs clang (CC=clang)")
  endif()
  # the library again, with libFuzzer's coverage instrumentation
  add_library(epi_fuzz_lib STATIC ${EPI_SOURCES})
  epi_configure_library(epi_fuzz_lib)
  target_compile_definitions(epi_fuzz_lib PUBLIC EPI_STATIC)
  target_compile_options(epi_fuzz_lib PRIVATE -fsanitize=fuzzer-no-link)
  get_target_property(_epi_io_sources epi_io SOURCES)
  list(TRANSFORM _epi_io_sources PREPEND ${PROJECT_SOURCE_DIR}/tools/io/)
  add_library(epi_fuzz_io STATIC ${_epi_io_sources})
  target_include_directories(epi_fuzz_io PUBLIC ${PROJECT_SOURCE_DIR}/tools/io)
  target_compile_options(epi_fuzz_io PRIVATE ${EPI_WARNINGS} -fsanitize=fuzzer-no-link)
  set(EPI_FUZZ_LIBFUZZER_EXTRA_io epi_fuzz_io)
endif()

foreach(_src IN LISTS EPI_FUZZ_SOURCES)
  get_filename_component(_name ${_src} NAME_WE)
  string(REGEX REPLACE "_fuzzer$" "" _name ${_name})
  set(_extra ${EPI_FUZZ_EXTRA_${_name}})

  add_executable(${_name}_replay ${_src} ${EPI_FUZZ_DIR}/standalone_driver.c)
  target_include_directories(${_name}_replay PRIVATE ${EPI_FUZZ_DIR})
  target_compile_options(${_name}_replay PRIVATE ${EPI_WARNINGS})
  target_link_libraries(${_name}_replay PRIVATE ${_extra} epipolar_static PkgConfig::LAPACKE m)
  if(EPI_BUILD_TESTS AND EXISTS ${EPI_FUZZ_DIR}/corpora/${_name})
    add_test(NAME fuzz_replay_${_name} COMMAND ${_name}_replay ${EPI_FUZZ_DIR}/corpora/${_name})
    set_tests_properties(fuzz_replay_${_name} PROPERTIES TIMEOUT 600 LABELS fuzz)
  endif()

  if(EPI_FUZZ_ENGINE STREQUAL "libfuzzer")
    add_executable(${_name}_fuzzer ${_src})
    target_include_directories(${_name}_fuzzer PRIVATE ${EPI_FUZZ_DIR})
    target_compile_options(${_name}_fuzzer PRIVATE ${EPI_WARNINGS} -fsanitize=fuzzer)
    target_link_options(${_name}_fuzzer PRIVATE -fsanitize=fuzzer)
    target_link_libraries(${_name}_fuzzer PRIVATE ${EPI_FUZZ_LIBFUZZER_EXTRA_${_name}} epi_fuzz_lib PkgConfig::LAPACKE m)
  endif()
endforeach()

# The seed writer (fuzz/make_corpora.sh runs it); needs the synthetic scenes.
add_executable(epi_make_seeds ${EPI_FUZZ_DIR}/make_seeds.c ${PROJECT_SOURCE_DIR}/tests/support/synth.c)
target_include_directories(epi_make_seeds PRIVATE ${EPI_FUZZ_DIR} ${PROJECT_SOURCE_DIR}/tests/support
                                                  ${PROJECT_SOURCE_DIR}/include)
target_compile_options(epi_make_seeds PRIVATE ${EPI_WARNINGS})
target_link_libraries(epi_make_seeds PRIVATE epipolar m) # the parameter query (param_query.h)

# SPDX-License-Identifier: BSD-3-Clause
# The epipolar command-line tool: public API only, installed with the library.
add_executable(epipolar_cli
  epipolar.c
  cli/names.c cli/json.c cli/geom.c cli/input.c cli/files.c cli/scene.c cli/cameras.c
  cli/fundamental.c cli/reconstruct.c cli/reconstruct_out.c cli/reconstruct_robust.c cli/demo.c cli/suggest.c cli/params.c cli/progress.c
  cli/estargs.c cli/essential.c cli/homography.c cli/help.c)
target_include_directories(epipolar_cli PRIVATE cli)
# colmap-verify reads and writes COLMAP databases with libsqlite3
pkg_check_modules(SQLITE3 QUIET IMPORTED_TARGET sqlite3)
if(SQLITE3_FOUND)
  target_sources(epipolar_cli PRIVATE cli/colmap.c cli/colmap_models.c io/colmap_db.c)
  target_link_libraries(epipolar_cli PRIVATE PkgConfig::SQLITE3)
  if(Threads_FOUND)
    target_compile_definitions(epipolar_cli PRIVATE EPI_CLI_THREADS=1)
    target_link_libraries(epipolar_cli PRIVATE Threads::Threads)
  endif()
else()
  target_sources(epipolar_cli PRIVATE cli/colmap_none.c)
  message(STATUS "epipolar colmap-verify: libsqlite3 not found, the command only says so")
endif()
target_compile_options(epipolar_cli PRIVATE ${EPI_WARNINGS})
target_link_libraries(epipolar_cli PRIVATE epipolar epi_io m)
set_target_properties(epipolar_cli PROPERTIES OUTPUT_NAME epipolar)
if(NOT APPLE)
  # run from the build tree and from an installed prefix alike
  set_target_properties(epipolar_cli PROPERTIES INSTALL_RPATH "$ORIGIN/../${CMAKE_INSTALL_LIBDIR}")
endif()

install(TARGETS epipolar_cli RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(FILES epipolar.1 DESTINATION ${CMAKE_INSTALL_MANDIR}/man1)

if(EPI_BUILD_TESTS)
  add_subdirectory(tests)
endif()

# SPDX-License-Identifier: BSD-3-Clause
# 3.20: `ctest --test-dir` (the README's and .ci/test.sh's test command); the
# build itself needs 3.18 (check_linker_flag).
cmake_minimum_required(VERSION 3.20)

# One source of truth for the version: the three lines in include/epipolar.h.
file(STRINGS include/epipolar.h _epi_version_lines REGEX "^#define EPI_VERSION_(MAJOR|MINOR|PATCH) ")
foreach(_line IN LISTS _epi_version_lines)
  if(_line MATCHES "^#define EPI_VERSION_(MAJOR|MINOR|PATCH) +([0-9]+)")
    set(EPI_VERSION_${CMAKE_MATCH_1} ${CMAKE_MATCH_2})
  endif()
endforeach()

project(libepipolar
  VERSION ${EPI_VERSION_MAJOR}.${EPI_VERSION_MINOR}.${EPI_VERSION_PATCH}
  DESCRIPTION "Statistically optimal fundamental matrix and two-view reconstruction"
  LANGUAGES C)

# The ABI version is kept apart from the API version: SOVERSION changes only
# when the ABI breaks (a symbol removed or changed), never for additions.
set(EPI_SOVERSION 1)

include(GNUInstallDirs)
include(CMakePackageConfigHelpers)
include(cmake/epi_link.cmake)
find_package(PkgConfig REQUIRED)
pkg_check_modules(LAPACKE REQUIRED IMPORTED_TARGET lapacke)

# Tests, benchmarks, fuzzers and bindings are on by default only when this is
# the top-level project, and each is then built only if its tools are found
# (cmake/epi_parts.cmake says which, and how to enable a skipped one).
if(CMAKE_SOURCE_DIR STREQUAL PROJECT_SOURCE_DIR)
  set(EPI_TOP_LEVEL ON)
else()
  set(EPI_TOP_LEVEL OFF)
endif()
option(EPI_BUILD_TESTS "Build the tests (needs Check)" ${EPI_TOP_LEVEL})
option(EPI_BUILD_TOOLS "Build the epipolar command-line tool" ON)
option(EPI_BUILD_BENCH "Build the benchmarks" ${EPI_TOP_LEVEL})
option(EPI_BUILD_FUZZ "Build the fuzz targets (libFuzzer with clang, replay driver otherwise)" ${EPI_TOP_LEVEL})
option(EPI_BUILD_PYTHON "Test the Python binding (needs python3 with venv and headers)" ${EPI_TOP_LEVEL})
option(EPI_BUILD_JAVA "Build the Java binding (needs SWIG and a JDK)" ${EPI_TOP_LEVEL})
option(EPI_WERROR "Treat warnings as errors" OFF)
option(EPI_TESTING "Build test hooks into the library (failing allocator); never for release" OFF)
set(EPI_SANITIZE "" CACHE STRING "Sanitizers for every target, e.g. address,undefined or thread")

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE RelWithDebInfo CACHE STRING "Build type" FORCE)
endif()

set(CMAKE_C_STANDARD 99)
set(CMAKE_C_STANDARD_REQUIRED ON)
set(CMAKE_C_EXTENSIONS OFF)
set(EPI_WARNINGS -Wall -Wextra -Wpedantic -Wshadow -Wstrict-prototypes -Wmissing-prototypes)
if(EPI_WERROR)
  list(APPEND EPI_WARNINGS -Werror)
endif()
if(EPI_SANITIZE)
  add_compile_options(-fsanitize=${EPI_SANITIZE} -fno-sanitize-recover=all -fno-omit-frame-pointer)
  add_link_options(-fsanitize=${EPI_SANITIZE})
endif()

# ---------------------------------------------------------------- library
file(GLOB_RECURSE EPI_SOURCES CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/src/*.c)
set(EPI_MAP ${PROJECT_SOURCE_DIR}/src/libepipolar.map)

# The newest node of the version script must match MAJOR.MINOR.
file(STRINGS ${EPI_MAP} _epi_map_nodes REGEX "^LIBEPIPOLAR_[0-9]+\\.[0-9]+")
list(GET _epi_map_nodes -1 _epi_last_node)
if(NOT _epi_last_node MATCHES "^LIBEPIPOLAR_${PROJECT_VERSION_MAJOR}\\.${PROJECT_VERSION_MINOR} ")
  message(FATAL_ERROR "src/libepipolar.map: newest node '${_epi_last_node}' does not match version ${PROJECT_VERSION_MAJOR}.${PROJECT_VERSION_MINOR}")
endif()

set(THREADS_PREFER_PTHREAD_FLAG ON)
find_package(Threads)
function(epi_configure_library target)
  target_include_directories(${target}
    PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>
    PRIVATE ${PROJECT_SOURCE_DIR}/src)
  target_compile_options(${target} PRIVATE ${EPI_WARNINGS})
  target_link_libraries(${target} PRIVATE PkgConfig::LAPACKE m)
  if(CMAKE_USE_PTHREADS_INIT) # the workers of epi_fmat_estimate_batch
    target_compile_definitions(${target} PRIVATE EPI_HAVE_PTHREADS=1)
    target_link_libraries(${target} PRIVATE Threads::Threads)
  endif()
  if(EPI_TESTING)
    target_compile_definitions(${target} PRIVATE EPI_TESTING=1)
  endif()
  set_target_properties(${target} PROPERTIES C_VISIBILITY_PRESET hidden POSITION_INDEPENDENT_CODE ON)
endfunction()

# The sources compile once, into an OBJECT library that both the shared and
# the static library are made of (position-independent, hidden visibility).
# EPI_BUILDING_DLL only matters on Windows (dllexport), where a static build
# would want its own compile without it.
add_library(epipolar_objects OBJECT ${EPI_SOURCES})
epi_configure_library(epipolar_objects)
target_compile_definitions(epipolar_objects PRIVATE EPI_BUILDING_DLL)

add_library(epipolar SHARED $<TARGET_OBJECTS:epipolar_objects>)
epi_configure_library(epipolar)
epi_link_options(epipolar)
set_target_properties(epipolar PROPERTIES
  VERSION ${PROJECT_VERSION} SOVERSION ${EPI_SOVERSION}
  LINK_DEPENDS ${EPI_MAP}
  EXPORT_NAME epipolar)

add_library(epipolar_static STATIC $<TARGET_OBJECTS:epipolar_objects>)
epi_configure_library(epipolar_static)
target_compile_definitions(epipolar_static PUBLIC EPI_STATIC)
set_target_properties(epipolar_static PROPERTIES OUTPUT_NAME epipolar EXPORT_NAME epipolar_static)

add_library(epipolar::epipolar ALIAS epipolar)
add_library(epipolar::epipolar_static ALIAS epipolar_static)

# the CLI's readers (tools/io), one internal library for every user
add_subdirectory(tools/io)

# ---------------------------------------------------------------- install
# the static link line of a fully static consumer (pkg-config, CMake package):
# the static archive names its link dependencies by name, not by the path of
# LAPACKE's shared library, so that -static finds the archives
include(cmake/epi_static_libs.cmake)
set_property(TARGET epipolar_static PROPERTY INTERFACE_LINK_LIBRARIES "")
foreach(_lib IN LISTS EPI_STATIC_LINK_LIBS)
  set_property(TARGET epipolar_static APPEND PROPERTY INTERFACE_LINK_LIBRARIES "$<LINK_ONLY:${_lib}>")
endforeach()
set_property(TARGET epipolar_static APPEND PROPERTY INTERFACE_LINK_DIRECTORIES ${EPI_STATIC_LINK_DIRS})
list(JOIN EPI_STATIC_LINK_LIBS " " EPI_STATIC_LINK_NAMES)
install(TARGETS epipolar epipolar_static EXPORT epipolarTargets
  LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
  RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(FILES include/epipolar.h include/epipolar_experimental.h DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(EXPORT epipolarTargets NAMESPACE epipolar:: DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/epipolar)
configure_package_config_file(cmake/epipolarConfig.cmake.in
  ${PROJECT_BINARY_DIR}/epipolarConfig.cmake
  INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/epipolar)
write_basic_package_version_file(${PROJECT_BINARY_DIR}/epipolarConfigVersion.cmake
  VERSION ${PROJECT_VERSION} COMPATIBILITY SameMajorVersion)
install(FILES ${PROJECT_BINARY_DIR}/epipolarConfig.cmake ${PROJECT_BINARY_DIR}/epipolarConfigVersion.cmake
  DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/epipolar)
# the .pc file finds its prefix from its own location, so an installed tree
# can be moved (and `cmake --install --prefix P` works without reconfiguring)
file(RELATIVE_PATH EPI_PC_TO_PREFIX "/_/${CMAKE_INSTALL_LIBDIR}/pkgconfig" "/_")
string(REGEX REPLACE "/$" "" EPI_PC_TO_PREFIX "${EPI_PC_TO_PREFIX}")
configure_file(pkgconfig/libepipolar.pc.in ${PROJECT_BINARY_DIR}/libepipolar.pc @ONLY)
install(FILES ${PROJECT_BINARY_DIR}/libepipolar.pc DESTINATION ${CMAKE_INSTALL_LIBDIR}/pkgconfig)

# ---------------------------------------------------------------- the rest
include(cmake/epi_parts.cmake)
include(cmake/epi_bench_opencv.cmake)
if(EPI_BUILD_TESTS)
  enable_testing()
  # every source file carries the licence (cmake/spdx.cmake); a test of its
  # own, so that it can be run alone: ctest -R '^spdx$'
  add_test(NAME spdx COMMAND ${CMAKE_COMMAND} -DROOT=${PROJECT_SOURCE_DIR} -DMODE=check
                             -P ${PROJECT_SOURCE_DIR}/cmake/spdx.cmake)
  if(EPI_BUILD_TOOLS AND NOT EPI_SANITIZE)
    # the README's example as a fully static program (pkg-config --static,
    # epipolar::epipolar_static); sanitizer runtimes do not link statically
    add_test(NAME consumer_static
      COMMAND sh ${PROJECT_SOURCE_DIR}/tests/consumer/static.sh ${PROJECT_BINARY_DIR} ${PROJECT_SOURCE_DIR}
              ${PROJECT_BINARY_DIR}/tests/consumer-static-work ${CMAKE_COMMAND})
    set_tests_properties(consumer_static PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 300)
  endif()
endif()
# each part is optional: option name, directory
set(_epi_parts EPI_BUILD_TOOLS tools EPI_BUILD_TESTS tests EPI_BUILD_BENCH bench EPI_BUILD_BENCH bench/robust
               EPI_BUILD_BENCH bench/homography
               EPI_BUILD_BENCH bench/calibrated
               EPI_BUILD_FUZZ fuzz
               EPI_BUILD_TESTS examples
               EPI_BUILD_PYTHON bindings/python EPI_BUILD_JAVA bindings/swig)
while(_epi_parts)
  list(POP_FRONT _epi_parts _opt _dir)
  if(${_opt} AND EXISTS ${PROJECT_SOURCE_DIR}/${_dir}/CMakeLists.txt)
    add_subdirectory(${_dir})
  endif()
endwhile()

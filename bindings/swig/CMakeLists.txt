# SPDX-License-Identifier: BSD-3-Clause
# SWIG bindings generated from include/epipolar.h (docs/java.md).
#
# Java: libepipolar_jni.so (the SWIG wrapper, linked to libepipolar.so) and
# epipolar.jar (package org.epipolar: the generated classes plus the
# idiomatic layer of bindings/java/src). Built when EPI_BUILD_JAVA is on and
# SWIG >= 4.0 and a JDK >= 11 (javac, jni.h) are found; skipped otherwise.
if(NOT EPI_BUILD_JAVA)
  return()
endif()

find_package(SWIG 4.0 QUIET)
find_package(Java 11 QUIET COMPONENTS Development Runtime)
find_package(JNI QUIET) # only its headers are used: JNI_FOUND also wants libjvm/libjawt
find_package(Python3 QUIET COMPONENTS Interpreter) # runs gen_swig.py
if(NOT SWIG_FOUND OR NOT Java_Development_FOUND OR NOT JAVA_INCLUDE_PATH OR NOT JAVA_INCLUDE_PATH2
   OR NOT Python3_Interpreter_FOUND)
  message(STATUS "Java binding: skipped, needs SWIG >= 4.0, a JDK >= 11 with jni.h and python3 (Debian: swig default-jdk-headless python3; -DEPI_BUILD_JAVA=OFF silences this)")
  return()
endif()
message(STATUS "Java binding: SWIG ${SWIG_VERSION}, Java ${Java_VERSION_STRING}")

include(UseSWIG)
include(UseJava)

set(EPI_JAVA_PACKAGE org.epipolar)
set(EPI_JNI_NAME epipolar_jni)
set(EPI_JAVA_JNI_INSTALL_DIR "${CMAKE_INSTALL_LIBDIR}/jni" CACHE STRING
    "Where the JNI library is installed (relative to the prefix)")
set(EPI_JAVA_JAR_INSTALL_DIR "${CMAKE_INSTALL_DATADIR}/java" CACHE STRING
    "Where epipolar.jar is installed (relative to the prefix)")

set(_epi_header ${PROJECT_SOURCE_DIR}/include/epipolar.h)
set(_epi_java_swig ${CMAKE_CURRENT_BINARY_DIR}/java-swig/org/epipolar)   # SWIG's .java
set(_epi_java_enums ${CMAKE_CURRENT_BINARY_DIR}/java-enums/org/epipolar) # the generator's
file(MAKE_DIRECTORY ${_epi_java_swig} ${_epi_java_enums})

# ---------------------------------------------------------------- generated .i
# The name lists, the %extend blocks and the Java enums, from the header as
# the C compiler's preprocessor reads it (gen_swig.py: no layout of the
# header matters). It runs whenever SWIG will (same inputs) and empties
# SWIG's output directory first, so no class of an older interface survives
# in the jar.
set(_epi_gen_i ${CMAKE_CURRENT_BINARY_DIR}/epipolar_gen.i)
add_custom_command(OUTPUT ${_epi_gen_i}
  COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/gen_swig.py
          --cc ${CMAKE_C_COMPILER} --include ${PROJECT_SOURCE_DIR}/include --output ${_epi_gen_i}
          --java-dir ${_epi_java_enums} --java-package ${EPI_JAVA_PACKAGE} --clean-dir ${_epi_java_swig}
  DEPENDS ${_epi_header} ${CMAKE_CURRENT_SOURCE_DIR}/gen_swig.py ${PROJECT_SOURCE_DIR}/bindings/python/gen_cdef.py
          ${CMAKE_CURRENT_SOURCE_DIR}/epipolar.i ${CMAKE_CURRENT_SOURCE_DIR}/epipolar_java.i
  COMMENT "Generating the SWIG name lists and Java enums from epipolar.h"
  VERBATIM)

# ---------------------------------------------------------------- JNI library
set(_epi_i ${CMAKE_CURRENT_SOURCE_DIR}/epipolar.i)
set_property(SOURCE ${_epi_i} PROPERTY SWIG_FLAGS -package ${EPI_JAVA_PACKAGE} -Werror)
set_property(SOURCE ${_epi_i} PROPERTY INCLUDE_DIRECTORIES
  ${PROJECT_SOURCE_DIR}/include ${CMAKE_CURRENT_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR})
set_property(SOURCE ${_epi_i} PROPERTY DEPENDS
  ${_epi_gen_i} ${CMAKE_CURRENT_SOURCE_DIR}/epipolar_java.i ${_epi_header})
swig_add_library(${EPI_JNI_NAME}
  TYPE MODULE
  LANGUAGE java
  OUTPUT_DIR ${_epi_java_swig}
  OUTFILE_DIR ${CMAKE_CURRENT_BINARY_DIR}/wrap
  SOURCES ${_epi_i})
target_include_directories(${EPI_JNI_NAME} PRIVATE ${JAVA_INCLUDE_PATH} ${JAVA_INCLUDE_PATH2})
target_link_libraries(${EPI_JNI_NAME} PRIVATE epipolar)
# The generated wrapper: every EPI_WARNINGS flag except -Wmissing-prototypes
# (JNI entry points are found by name and have no prototypes) and -Wshadow
# (a function's count hides the file-scope sentinel epi_swig_n on purpose,
# see epipolar_java.i); SWIG's pointer conversions need -fno-strict-aliasing,
# as SWIG's manual says.
set(_epi_wrap_warnings ${EPI_WARNINGS})
list(REMOVE_ITEM _epi_wrap_warnings -Wmissing-prototypes -Wshadow)
target_compile_options(${EPI_JNI_NAME} PRIVATE ${_epi_wrap_warnings} -fno-strict-aliasing)
file(RELATIVE_PATH _epi_jni_to_lib
  ${CMAKE_INSTALL_PREFIX}/${EPI_JAVA_JNI_INSTALL_DIR} ${CMAKE_INSTALL_PREFIX}/${CMAKE_INSTALL_LIBDIR})
set_target_properties(${EPI_JNI_NAME} PROPERTIES
  PREFIX "lib"
  C_VISIBILITY_PRESET default
  LIBRARY_OUTPUT_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR}
  INSTALL_RPATH "$ORIGIN/${_epi_jni_to_lib}")
epi_link_options_no_undefined(${EPI_JNI_NAME})

# ---------------------------------------------------------------- JNI library in the jar
# The jar also carries a JNI library of its own, built from the same SWIG
# wrapper but linked to the static archive, so that it needs only LAPACKE at
# run time: NativeLibrary extracts and loads it when no installed JNI
# library is found, and a program runs with nothing but the jar on its class
# path. One platform per jar: the one it is built on.
string(TOLOWER "${CMAKE_SYSTEM_NAME}-${CMAKE_SYSTEM_PROCESSOR}" EPI_JNI_PLATFORM)
set(EPI_JNI_RESOURCE_DIR org/epipolar/native/${EPI_JNI_PLATFORM})
set(_epi_jar_native ${CMAKE_CURRENT_BINARY_DIR}/jar-native)
set(_epi_wrap_c ${CMAKE_CURRENT_BINARY_DIR}/wrap/epipolarJAVA_wrap.c)
set_source_files_properties(${_epi_wrap_c} PROPERTIES GENERATED ON)
add_library(epipolar_jni_embedded MODULE ${_epi_wrap_c})
add_dependencies(epipolar_jni_embedded ${EPI_JNI_NAME})
target_include_directories(epipolar_jni_embedded PRIVATE ${JAVA_INCLUDE_PATH} ${JAVA_INCLUDE_PATH2})
target_link_libraries(epipolar_jni_embedded PRIVATE epipolar_static)
target_compile_options(epipolar_jni_embedded PRIVATE ${_epi_wrap_warnings} -fno-strict-aliasing)
set_target_properties(epipolar_jni_embedded PROPERTIES
  PREFIX "lib" OUTPUT_NAME ${EPI_JNI_NAME}
  C_VISIBILITY_PRESET default
  LIBRARY_OUTPUT_DIRECTORY ${_epi_jar_native}/${EPI_JNI_RESOURCE_DIR})
# only the Java_* entry points are exported (not the archive's epi_*), and
# only the libraries it calls are needed
include(CheckLinkerFlag)
check_linker_flag(C "LINKER:--exclude-libs,ALL" EPI_LINKER_EXCLUDE_LIBS)
check_linker_flag(C "LINKER:--as-needed" EPI_LINKER_AS_NEEDED)
if(EPI_LINKER_EXCLUDE_LIBS)
  target_link_options(epipolar_jni_embedded PRIVATE "LINKER:--exclude-libs,ALL")
endif()
if(EPI_LINKER_AS_NEEDED)
  target_link_options(epipolar_jni_embedded PRIVATE "LINKER:--as-needed")
endif()
epi_link_options_no_undefined(epipolar_jni_embedded)

# ---------------------------------------------------------------- jar
# SWIG writes one .java file per class; their list is made after it ran
# (list_java.cmake also rejects SWIGTYPE_p_* classes: a raw C pointer that
# no typemap covers must never reach Java).
set(_epi_java_list ${CMAKE_CURRENT_BINARY_DIR}/generated_java_sources.txt)
add_custom_command(OUTPUT ${_epi_java_list}
  COMMAND ${CMAKE_COMMAND} "-DDIRS=${_epi_java_swig}|${_epi_java_enums}" -DOUTPUT=${_epi_java_list}
          -P ${CMAKE_CURRENT_SOURCE_DIR}/list_java.cmake
  DEPENDS ${EPI_JNI_NAME} ${CMAKE_CURRENT_SOURCE_DIR}/list_java.cmake
  COMMENT "Listing the Java sources generated by SWIG"
  VERBATIM)

file(RELATIVE_PATH EPI_JNI_DIR_FROM_JAR_DIR
  ${CMAKE_INSTALL_PREFIX}/${EPI_JAVA_JAR_INSTALL_DIR} ${CMAKE_INSTALL_PREFIX}/${EPI_JAVA_JNI_INSTALL_DIR})
configure_file(${PROJECT_SOURCE_DIR}/bindings/java/src/org/epipolar/NativeLibraryConfig.java.in
  ${CMAKE_CURRENT_BINARY_DIR}/config/org/epipolar/NativeLibraryConfig.java @ONLY)
file(GLOB _epi_java_sources CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/bindings/java/src/org/epipolar/*.java)
file(WRITE ${CMAKE_CURRENT_BINARY_DIR}/MANIFEST.MF
  "Automatic-Module-Name: ${EPI_JAVA_PACKAGE}\nImplementation-Title: libepipolar\nImplementation-Version: ${PROJECT_VERSION}\n"
  "Bundle-License: BSD-3-Clause\n")
configure_file(${PROJECT_SOURCE_DIR}/LICENSE ${_epi_jar_native}/META-INF/LICENSE COPYONLY)

set(EPI_JAVA_FLAGS --release 11 -encoding UTF-8 -Xlint:all -Xlint:-options)
if(EPI_WERROR)
  list(APPEND EPI_JAVA_FLAGS -Werror)
endif()
set(CMAKE_JAVA_COMPILE_FLAGS ${EPI_JAVA_FLAGS})
add_jar(epipolar_java
  SOURCES ${_epi_java_sources} ${CMAKE_CURRENT_BINARY_DIR}/config/org/epipolar/NativeLibraryConfig.java
          "@${_epi_java_list}"
  OUTPUT_NAME epipolar
  VERSION ${PROJECT_VERSION}
  MANIFEST ${CMAKE_CURRENT_BINARY_DIR}/MANIFEST.MF
  OUTPUT_DIR ${CMAKE_CURRENT_BINARY_DIR})
add_dependencies(epipolar_java ${EPI_JNI_NAME} epipolar_jni_embedded)
get_target_property(EPI_JAVA_JAR epipolar_java JAR_FILE)
# the embedded JNI library and the licence go in after the classes
add_custom_command(TARGET epipolar_java POST_BUILD
  COMMAND ${Java_JAR_EXECUTABLE} uf ${EPI_JAVA_JAR} -C ${_epi_jar_native}
          ${EPI_JNI_RESOURCE_DIR}/$<TARGET_FILE_NAME:epipolar_jni_embedded> -C ${_epi_jar_native} META-INF/LICENSE
  COMMENT "Adding the JNI library (${EPI_JNI_RESOURCE_DIR}) and LICENSE to epipolar.jar"
  VERBATIM)

install(TARGETS ${EPI_JNI_NAME} LIBRARY DESTINATION ${EPI_JAVA_JNI_INSTALL_DIR})
install_jar(epipolar_java DESTINATION ${EPI_JAVA_JAR_INSTALL_DIR}) # epipolar-X.Y.Z.jar and the epipolar.jar link

# ---------------------------------------------------------------- tests, example
add_subdirectory(${PROJECT_SOURCE_DIR}/bindings/java ${CMAKE_CURRENT_BINARY_DIR}/java-tests)

# a program with only the jar on its class path loads the JNI library from the jar
if(EPI_BUILD_TESTS)
  add_test(NAME java_jar_only
    COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/test_jar_only.sh ${Java_JAVA_EXECUTABLE} ${EPI_JAVA_JAR}
            ${PROJECT_SOURCE_DIR}/examples/java/FundamentalExample.java ${CMAKE_CURRENT_BINARY_DIR}/jar-only)
  set_tests_properties(java_jar_only PROPERTIES
    LABELS java TIMEOUT 300
    PASS_REGULAR_EXPRESSION "F = "
    FAIL_REGULAR_EXPRESSION "WARNING in native method|FATAL ERROR in native method|Exception in thread")
endif()

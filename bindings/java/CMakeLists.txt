# SPDX-License-Identifier: BSD-3-Clause
# Java tests (JUnit 5) and the Java example; added by bindings/swig/CMakeLists.txt
# once the jar and the JNI library are defined (variables EPI_JAVA_JAR, EPI_JNI_NAME).
#
# Tests compare the binding with the C API run in a separate process by
# epi_java_reference (tests/reference.c). They run under ctest with
# -Xcheck:jni, and fail on its warnings.

set(EPI_SHARED_DATA "${PROJECT_SOURCE_DIR}/../shared/data" CACHE PATH "VGG data used by the tests")

# ---------------------------------------------------------------- example
add_jar(epipolar_java_example
  SOURCES ${PROJECT_SOURCE_DIR}/examples/java/FundamentalExample.java
  INCLUDE_JARS epipolar_java
  OUTPUT_NAME epipolar-example
  OUTPUT_DIR ${CMAKE_CURRENT_BINARY_DIR})
get_target_property(_epi_example_jar epipolar_java_example JAR_FILE)

if(NOT EPI_BUILD_TESTS)
  return()
endif()

# ---------------------------------------------------------------- C reference
add_executable(epi_java_reference tests/reference.c
  ${PROJECT_SOURCE_DIR}/tests/support/synth.c ${PROJECT_SOURCE_DIR}/tools/io/vgg.c)
target_include_directories(epi_java_reference PRIVATE
  ${PROJECT_SOURCE_DIR}/tests/support ${PROJECT_SOURCE_DIR}/tools/io)
target_compile_options(epi_java_reference PRIVATE ${EPI_WARNINGS})
target_link_libraries(epi_java_reference PRIVATE epipolar m)

# ---------------------------------------------------------------- example, installed copy
add_test(NAME java_example
  COMMAND ${Java_JAVA_EXECUTABLE} -Xcheck:jni -cp "${EPI_JAVA_JAR}:${_epi_example_jar}" FundamentalExample)
set_tests_properties(java_example PROPERTIES
  LABELS java
  PASS_REGULAR_EXPRESSION "F = "
  FAIL_REGULAR_EXPRESSION "WARNING in native method|FATAL ERROR in native method|Exception in thread")

# The jar from an installed copy, with no library path: the loader must
# find the JNI library from the jar's location (NativeLibrary.java).
add_test(NAME java_installed
  COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/tests/run_installed.sh ${CMAKE_COMMAND} ${PROJECT_BINARY_DIR}
          ${CMAKE_CURRENT_BINARY_DIR}/installed ${Java_JAVA_EXECUTABLE} ${_epi_example_jar}
          ${EPI_JAVA_JAR_INSTALL_DIR})
set_tests_properties(java_installed PROPERTIES LABELS java TIMEOUT 300 PASS_REGULAR_EXPRESSION "F = ")

# ---------------------------------------------------------------- JUnit 5
# junit-platform-console-standalone (one jar: the JUnit Jupiter API, params
# and the console launcher) from Maven Central, fetched once per build tree
# and checked against its SHA-256. Offline: set EPI_JUNIT_JAR to a copy; a
# copy in ~/.m2 is used when present. Without it the JUnit tests are
# registered but report "skipped", so that the gap stays visible.
set(EPI_JUNIT_VERSION 1.11.4)
set(EPI_JUNIT_SHA256 b016ef6b1c3454d6d7c2c88ce081dabf289699686af6622d6e4e2e1b54b4a2fc)
set(EPI_MAVEN_REPOSITORY "https://repo1.maven.org/maven2" CACHE STRING "Maven repository for JUnit")
set(EPI_JUNIT_JAR "" CACHE FILEPATH "junit-platform-console-standalone-${EPI_JUNIT_VERSION}.jar (empty: download)")

set(_epi_junit_name junit-platform-console-standalone-${EPI_JUNIT_VERSION}.jar)
set(_epi_junit_path org/junit/platform/junit-platform-console-standalone/${EPI_JUNIT_VERSION}/${_epi_junit_name})
set(_epi_junit "")
if(EPI_JUNIT_JAR)
  if(EXISTS "${EPI_JUNIT_JAR}")
    set(_epi_junit "${EPI_JUNIT_JAR}")
  else()
    message(WARNING "EPI_JUNIT_JAR=${EPI_JUNIT_JAR} does not exist")
  endif()
elseif(EXISTS "$ENV{HOME}/.m2/repository/${_epi_junit_path}")
  set(_epi_junit "$ENV{HOME}/.m2/repository/${_epi_junit_path}")
else()
  set(_epi_cached ${PROJECT_BINARY_DIR}/_deps/${_epi_junit_name})
  if(EXISTS ${_epi_cached})
    file(SHA256 ${_epi_cached} _epi_sum)
    if(NOT _epi_sum STREQUAL EPI_JUNIT_SHA256)
      file(REMOVE ${_epi_cached})
    endif()
  endif()
  foreach(_attempt 1 2 3)
    if(EXISTS ${_epi_cached})
      break()
    endif()
    message(STATUS "Java tests: downloading ${_epi_junit_name} (attempt ${_attempt})")
    file(DOWNLOAD ${EPI_MAVEN_REPOSITORY}/${_epi_junit_path} ${_epi_cached}.part
      EXPECTED_HASH SHA256=${EPI_JUNIT_SHA256} TLS_VERIFY ON TIMEOUT 300 INACTIVITY_TIMEOUT 60
      STATUS _epi_status)
    list(GET _epi_status 0 _epi_code)
    if(_epi_code EQUAL 0)
      file(RENAME ${_epi_cached}.part ${_epi_cached})
    else()
      file(REMOVE ${_epi_cached}.part)
      message(STATUS "Java tests: download failed: ${_epi_status}")
    endif()
  endforeach()
  if(EXISTS ${_epi_cached})
    set(_epi_junit ${_epi_cached})
  endif()
endif()

set(_epi_junit_classes FundamentalEstimatorTest BadInputTest ReconstructionTest CleanerTest EssentialTest CamerasTest ParameterTest HomographyTest
    RobustReconstructionTest)
set(_epi_junit_data_classes MertonCollegeTest)

if(NOT _epi_junit)
  message(WARNING "Java tests: no JUnit jar (set EPI_JUNIT_JAR); they will report 'skipped'")
  foreach(_cls IN LISTS _epi_junit_classes _epi_junit_data_classes)
    add_test(NAME java_${_cls}
      COMMAND ${CMAKE_COMMAND} -E echo "no ${_epi_junit_name}: set EPI_JUNIT_JAR and reconfigure")
    set_tests_properties(java_${_cls} PROPERTIES LABELS java SKIP_REGULAR_EXPRESSION "no ${_epi_junit_name}")
  endforeach()
  return()
endif()

file(GLOB _epi_test_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/tests/org/epipolar/*.java)
add_jar(epipolar_java_tests
  SOURCES ${_epi_test_sources}
  INCLUDE_JARS epipolar_java ${_epi_junit}
  OUTPUT_NAME epipolar-tests
  OUTPUT_DIR ${CMAKE_CURRENT_BINARY_DIR})
get_target_property(_epi_tests_jar epipolar_java_tests JAR_FILE)

foreach(_cls IN LISTS _epi_junit_classes _epi_junit_data_classes)
  # CleanerTest measures the process's resident memory: a fixed Java heap
  # keeps the JVM's own growth (which depends on the machine's memory and
  # load) out of what it measures, the C handles that are not freed
  set(_epi_heap)
  if(_cls STREQUAL "CleanerTest")
    set(_epi_heap -Xms64m -Xmx64m)
  endif()
  set(_cmd ${Java_JAVA_EXECUTABLE} -Xcheck:jni ${_epi_heap}
    -Depipolar.test.reference=$<TARGET_FILE:epi_java_reference>
    -Depipolar.test.data=${EPI_SHARED_DATA}
    -jar ${_epi_junit} execute --disable-banner --details=tree --fail-if-no-tests
    --class-path "${_epi_tests_jar}:${EPI_JAVA_JAR}" --select-class org.epipolar.${_cls})
  if(_cls IN_LIST _epi_junit_data_classes)
    # ctest reports "skipped" when the data are absent
    set(_cmd sh ${CMAKE_CURRENT_SOURCE_DIR}/tests/skip_without.sh ${EPI_SHARED_DATA}/merton_college_1 ${_cmd})
  endif()
  add_test(NAME java_${_cls} COMMAND ${_cmd})
  set_tests_properties(java_${_cls} PROPERTIES
    LABELS java SKIP_RETURN_CODE 77 TIMEOUT 600
    FAIL_REGULAR_EXPRESSION "WARNING in native method|FATAL ERROR in native method")
endforeach()

# The binding does not depend on the header's layout: clang-format a copy of
# epipolar.h, build the library and the binding against it, run the tests
# above (skipped without clang-format).
add_test(NAME java_formatted_header
  COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/tests/formatted_header.sh ${PROJECT_SOURCE_DIR}
          ${CMAKE_CURRENT_BINARY_DIR}/formatted ${CMAKE_COMMAND} ${_epi_junit} Google ${PROJECT_BINARY_DIR}/bindings/swig)
set_tests_properties(java_formatted_header PROPERTIES LABELS java SKIP_RETURN_CODE 77 TIMEOUT 1200)

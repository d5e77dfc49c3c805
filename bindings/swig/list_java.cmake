# SPDX-License-Identifier: BSD-3-Clause
# Write the javac argument file listing the .java files in DIRS (SWIG's
# output and the generated enums), and reject SWIGTYPE_p_* classes: SWIG
# makes one for a C pointer that no typemap of epipolar_java.i covers, and a
# raw pointer must never reach Java.
#   cmake "-DDIRS=<dir>|<dir>" -DOUTPUT=<file> -P list_java.cmake
cmake_minimum_required(VERSION 3.16)
string(REPLACE "|" ";" DIRS "${DIRS}")
set(sources "")
foreach(d IN LISTS DIRS)
  file(GLOB s "${d}/*.java")
  list(APPEND sources ${s})
endforeach()
set(text "")
foreach(f IN LISTS sources)
  get_filename_component(name "${f}" NAME)
  if(name MATCHES "^SWIGTYPE_")
    message(FATAL_ERROR "SWIG wrapped a raw C pointer as ${name}: give the parameter a name that "
                        "a typemap of bindings/swig/epipolar_java.i covers, or add a typemap")
  endif()
  string(APPEND text "\"${f}\"\n")
endforeach()
file(WRITE "${OUTPUT}" "${text}")

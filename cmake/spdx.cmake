# SPDX-License-Identifier: BSD-3-Clause
# The licence line of every source file (LICENSE is BSD-3-Clause).
#
#   cmake -DROOT=<source dir> -DMODE=check -P cmake/spdx.cmake   (ctest `spdx`)
#   cmake -DROOT=<source dir> -DMODE=apply -P cmake/spdx.cmake   (adds the missing lines)
#
# A file carries the line when one of its first five lines holds
# "SPDX-License-Identifier: BSD-3-Clause". `apply` writes it as the file's
# first line, in the file's comment syntax, after a "#!" line if there is one.
# CMake only, so that the check needs no interpreter beyond the build's own.
cmake_minimum_required(VERSION 3.20)
if(NOT ROOT OR NOT MODE MATCHES "^(check|apply)$")
  message(FATAL_ERROR "usage: cmake -DROOT=DIR -DMODE=check|apply -P spdx.cmake")
endif()
get_filename_component(ROOT "${ROOT}" ABSOLUTE) # "." would defeat the exclusions below
set(_id "SPDX-License-Identifier: BSD-3-Clause")

# the comment syntax of each kind of file
set(_slash_star "[.](c|h|i|map)$")
set(_slash_slash "[.](cpp|java|java[.]in)$")
set(_hash "([.](py|pyi|sh|cmake|toml|in)|CMakeLists[.]txt|/[.]ci/run|/debian/rules|/MANIFEST[.]in)$")
set(_roff "[.][1-8]$")

file(GLOB_RECURSE _files LIST_DIRECTORIES false RELATIVE ${ROOT}
  ${ROOT}/*.c ${ROOT}/*.h ${ROOT}/*.i ${ROOT}/*.map ${ROOT}/*.cpp ${ROOT}/*.java ${ROOT}/*.java.in
  ${ROOT}/*.py ${ROOT}/*.pyi ${ROOT}/*.sh ${ROOT}/*.cmake ${ROOT}/*.toml ${ROOT}/*.in
  ${ROOT}/CMakeLists.txt ${ROOT}/.ci/run ${ROOT}/debian/rules ${ROOT}/*.1)
# build trees, generated and third-party files, and the fuzz corpora
list(FILTER _files EXCLUDE REGEX "^([.]git/|build[^/]*/|.*/build/|fuzz/corpora/|debian/(\\.debhelper|tmp|lib|epipolar|python3)|bindings/python/csrc/|.*[.]egg-info/|.*/venv/)")

set(_missing "")
foreach(_f IN LISTS _files)
  set(_path ${ROOT}/${_f})
  if(IS_SYMLINK ${_path})
    continue()
  endif()
  file(STRINGS ${_path} _head LIMIT_COUNT 5)
  string(FIND "${_head}" "${_id}" _at)
  if(NOT _at EQUAL -1)
    continue()
  endif()
  if(MODE STREQUAL "check")
    list(APPEND _missing ${_f})
    continue()
  endif()
  set(_p "/${_f}")
  if(_p MATCHES "${_slash_star}")
    set(_line "/* ${_id} */")
  elseif(_p MATCHES "${_slash_slash}")
    set(_line "// ${_id}")
  elseif(_p MATCHES "${_hash}")
    set(_line "# ${_id}")
  elseif(_p MATCHES "${_roff}")
    set(_line ".\\\" ${_id}")
  else()
    message(WARNING "spdx: no comment syntax known for ${_f}")
    continue()
  endif()
  file(READ ${_path} _text)
  if(_text MATCHES "^#![^\n]*\n")
    string(LENGTH "${CMAKE_MATCH_0}" _n)
    string(SUBSTRING "${_text}" 0 ${_n} _first)
    string(SUBSTRING "${_text}" ${_n} -1 _rest)
    file(WRITE ${_path} "${_first}${_line}\n${_rest}")
  else()
    file(WRITE ${_path} "${_line}\n${_text}")
  endif()
  message(STATUS "spdx: added to ${_f}")
endforeach()

if(_missing)
  list(LENGTH _missing _n)
  list(JOIN _missing "\n  " _list)
  message(FATAL_ERROR "spdx: ${_n} source files lack '${_id}' in their first five lines:\n  ${_list}\n"
          "Add it with: cmake -DROOT=. -DMODE=apply -P cmake/spdx.cmake")
endif()
list(LENGTH _files _n)
message(STATUS "spdx: ${_n} source files carry ${_id}")

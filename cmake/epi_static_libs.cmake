# SPDX-License-Identifier: BSD-3-Clause
# What a fully static program (-static) must link after libepipolar.a:
# LAPACKE's static libraries (pkg-config --static lapacke), then the run-time
# libraries of the language LAPACK is written in. Debian's reference LAPACK is
# Fortran, and its lapack.pc does not name libgfortran, so the configure step
# finds them by trying static links of a LAPACKE call.
#
# Sets EPI_STATIC_LINK_LIBS (library names, in link order, for the exported
# epipolar::epipolar_static) and EPI_PC_LIBS_PRIVATE (for libepipolar.pc).
set(EPI_STATIC_EXTRA_LIBS "" CACHE STRING
    "Run-time libraries a static link needs after LAPACK, e.g. gfortran;quadmath (empty: found by probing)")

if(NOT EPI_STATIC_EXTRA_LIBS AND NOT DEFINED CACHE{EPI_STATIC_PROBED})
  set(_probe_dir ${PROJECT_BINARY_DIR}/CMakeFiles/epi_static_probe)
  file(WRITE ${_probe_dir}/probe.c
    "#include <lapacke.h>\n"
    "int main(void) {\n"
    "  double a[4] = {2, 1, 1, 3}, s[2], u[4], vt[4], work[2];\n"
    "  return LAPACKE_dgesvd(LAPACK_ROW_MAJOR, 'A', 'A', 2, 2, a, 2, s, u, 2, vt, 2, work) != 0;\n"
    "}\n")
  set(_found "")
  foreach(_extra "" "gfortran" "gfortran;quadmath")
    string(MAKE_C_IDENTIFIER "epi_static_${_extra}" _id)
    try_compile(_ok ${_probe_dir}/${_id} ${_probe_dir}/probe.c
      CMAKE_FLAGS "-DINCLUDE_DIRECTORIES=${LAPACKE_INCLUDE_DIRS}" "-DLINK_DIRECTORIES=${LAPACKE_STATIC_LIBRARY_DIRS}"
      LINK_OPTIONS -static
      LINK_LIBRARIES ${LAPACKE_STATIC_LIBRARIES} ${_extra} m
      OUTPUT_VARIABLE _out)
    if(_ok)
      set(_found "${_extra}")
      break()
    endif()
  endforeach()
  if(_ok)
    set(EPI_STATIC_PROBED "${_found}" CACHE INTERNAL "run-time libraries found for a static LAPACKE link")
  else()
    set(EPI_STATIC_PROBED "" CACHE INTERNAL "")
    set(EPI_STATIC_PROBE_FAILED ON CACHE INTERNAL "")
  endif()
endif()
if(EPI_STATIC_EXTRA_LIBS)
  set(_epi_extra ${EPI_STATIC_EXTRA_LIBS})
else()
  set(_epi_extra ${EPI_STATIC_PROBED})
endif()
if(EPI_STATIC_PROBE_FAILED AND NOT EPI_STATIC_EXTRA_LIBS)
  message(STATUS "Static linking: no fully static LAPACKE link works here (Debian: libc6-dev, liblapacke-dev, "
                 "libgfortran-12-dev); set EPI_STATIC_EXTRA_LIBS if LAPACK needs more run-time libraries")
else()
  message(STATUS "Static linking: after LAPACKE, links '${_epi_extra}'")
endif()

set(EPI_STATIC_LINK_LIBS ${LAPACKE_STATIC_LIBRARIES} ${_epi_extra} m)
list(REMOVE_DUPLICATES EPI_STATIC_LINK_LIBS)
# the workers of epi_fmat_estimate_batch: -pthread, also where the C library
# holds the pthread functions (CMAKE_THREAD_LIBS_INIT is empty there)
if(CMAKE_USE_PTHREADS_INIT)
  list(APPEND EPI_STATIC_LINK_LIBS -pthread)
endif()
# LAPACKE's library directories that the linker does not search anyway
set(EPI_STATIC_LINK_DIRS "")
foreach(_d IN LISTS LAPACKE_STATIC_LIBRARY_DIRS)
  if(NOT _d IN_LIST CMAKE_C_IMPLICIT_LINK_DIRECTORIES)
    list(APPEND EPI_STATIC_LINK_DIRS ${_d})
  endif()
endforeach()
list(REMOVE_DUPLICATES EPI_STATIC_LINK_DIRS)

# pkg-config --static puts Requires.private's libraries after Libs.private,
# but the run-time libraries must follow LAPACK: with any of them, Libs.private
# repeats LAPACKE's static libraries before them.
set(EPI_PC_LIBS_PRIVATE "")
if(_epi_extra)
  foreach(_d IN LISTS EPI_STATIC_LINK_DIRS)
    string(APPEND EPI_PC_LIBS_PRIVATE "-L${_d} ")
  endforeach()
  foreach(_l IN LISTS LAPACKE_STATIC_LIBRARIES _epi_extra)
    string(APPEND EPI_PC_LIBS_PRIVATE "-l${_l} ")
  endforeach()
endif()
string(APPEND EPI_PC_LIBS_PRIVATE "-lm")
if(CMAKE_USE_PTHREADS_INIT)
  string(APPEND EPI_PC_LIBS_PRIVATE " -pthread")
endif()

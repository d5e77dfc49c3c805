# SPDX-License-Identifier: BSD-3-Clause
# Linker flags of the shared library, used only where the linker takes them:
# a version script (GNU ld, gold, lld, mold) and undefined symbols as errors
# (--no-undefined there, -undefined,error for Apple's ld64).
include(CheckLinkerFlag)
set(_epi_probe_map ${PROJECT_BINARY_DIR}/CMakeFiles/epi_probe.map)
file(WRITE ${_epi_probe_map} "EPI_PROBE { global: main; local: *; };\n")
check_linker_flag(C "LINKER:--version-script=${_epi_probe_map}" EPI_LINKER_VERSION_SCRIPT)
check_linker_flag(C "LINKER:--no-undefined" EPI_LINKER_NO_UNDEFINED)
if(APPLE)
  check_linker_flag(C "LINKER:-undefined,error" EPI_LINKER_UNDEFINED_ERROR)
endif()
if(NOT EPI_LINKER_VERSION_SCRIPT)
  message(STATUS "Linker takes no version script: the shared library exports every EPI_API symbol unversioned")
endif()

# epi_link_options(target): the flags above that this linker accepts
function(epi_link_options target)
  if(EPI_LINKER_VERSION_SCRIPT)
    target_link_options(${target} PRIVATE "LINKER:--version-script=${EPI_MAP}")
  endif()
  epi_link_options_no_undefined(${target})
endfunction()

# epi_link_options_no_undefined(target): undefined symbols are link errors
function(epi_link_options_no_undefined target)
  if(EPI_LINKER_NO_UNDEFINED)
    target_link_options(${target} PRIVATE "LINKER:--no-undefined")
  elseif(EPI_LINKER_UNDEFINED_ERROR)
    target_link_options(${target} PRIVATE "LINKER:-undefined,error")
  endif()
endfunction()

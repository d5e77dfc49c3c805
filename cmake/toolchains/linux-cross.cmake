# SPDX-License-Identifier: BSD-3-Clause
# Cross-compiling libepipolar for another Linux architecture with Debian's
# cross compilers and multiarch libraries (docs/embedded.md):
#
#   dpkg --add-architecture arm64 && apt-get update
#   apt-get install crossbuild-essential-arm64 qemu-user liblapacke-dev:arm64 check:arm64
#   cmake -S . -B build-arm64 -DCMAKE_TOOLCHAIN_FILE=cmake/toolchains/linux-cross.cmake \
#         -DEPI_TRIPLET=aarch64-linux-gnu
#
# EPI_TRIPLET is the GNU triplet: aarch64-linux-gnu (arm64), arm-linux-gnueabihf
# (armhf), ... The compilers are <triplet>-gcc / <triplet>-g++; pkg-config reads
# the target's .pc files only (LAPACKE, Check); tests run under qemu-user
# (CMAKE_CROSSCOMPILING_EMULATOR) when it is installed.
if(NOT EPI_TRIPLET)
  set(EPI_TRIPLET aarch64-linux-gnu)
endif()
set(EPI_TRIPLET ${EPI_TRIPLET} CACHE STRING "GNU triplet of the target")
# try_compile projects re-read this file: pass the triplet on
list(APPEND CMAKE_TRY_COMPILE_PLATFORM_VARIABLES EPI_TRIPLET)

string(REGEX MATCH "^[^-]+" _epi_cpu "${EPI_TRIPLET}")
set(CMAKE_SYSTEM_NAME Linux)
set(CMAKE_SYSTEM_PROCESSOR ${_epi_cpu})
set(CMAKE_C_COMPILER ${EPI_TRIPLET}-gcc)
set(CMAKE_CXX_COMPILER ${EPI_TRIPLET}-g++)

# multiarch: the target's libraries and .pc files live in /usr/lib/<triplet>
set(CMAKE_LIBRARY_ARCHITECTURE ${EPI_TRIPLET})
set(CMAKE_FIND_ROOT_PATH /usr/${EPI_TRIPLET})
set(CMAKE_FIND_ROOT_PATH_MODE_PROGRAM NEVER)
set(CMAKE_FIND_ROOT_PATH_MODE_LIBRARY BOTH)
set(CMAKE_FIND_ROOT_PATH_MODE_INCLUDE BOTH)
set(ENV{PKG_CONFIG_LIBDIR} "/usr/lib/${EPI_TRIPLET}/pkgconfig:/usr/share/pkgconfig")
set(ENV{PKG_CONFIG_PATH} "")

# qemu-user runs the tests; it finds the target's loader and libraries in
# their multiarch places (/lib/ld-linux-*.so, /usr/lib/<triplet>)
set(_epi_qemu_cpu ${_epi_cpu})
if(_epi_cpu STREQUAL "arm")
  set(_epi_qemu_cpu arm)
endif()
find_program(EPI_QEMU NAMES qemu-${_epi_qemu_cpu} qemu-${_epi_qemu_cpu}-static)
if(EPI_QEMU)
  set(CMAKE_CROSSCOMPILING_EMULATOR ${EPI_QEMU})
endif()

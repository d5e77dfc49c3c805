# SPDX-License-Identifier: BSD-3-Clause
# A fully static program (-static) from the exported epipolar::epipolar_static:
# the package must name everything a static link needs (LAPACKE, LAPACK, BLAS
# and LAPACK's run-time libraries). EXAMPLE is the C file to build.
cmake_minimum_required(VERSION 3.20)
project(epipolar_static_consumer C)
find_package(epipolar 1 CONFIG REQUIRED)
add_executable(example_static ${EXAMPLE})
target_link_libraries(example_static PRIVATE epipolar::epipolar_static)
target_link_options(example_static PRIVATE -static)

# SPDX-License-Identifier: BSD-3-Clause
cmake_minimum_required(VERSION 3.16)
project(epipolar_consumer C)
find_package(epipolar 1 CONFIG REQUIRED)
add_executable(consumer_cmake main.c)
target_link_libraries(consumer_cmake PRIVATE epipolar::epipolar m)
add_executable(consumer_cmake_static main.c)
target_link_libraries(consumer_cmake_static PRIVATE epipolar::epipolar_static m)

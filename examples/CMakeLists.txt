# SPDX-License-Identifier: BSD-3-Clause
# A program outside isoplane that uses an installed isoplane: build it against an install prefix,
#   cmake -S examples -B build-examples -DCMAKE_PREFIX_PATH=<prefix> && cmake --build build-examples
# lookup_cpp uses the C++ API, lookup_c the C API; both print the same line for the same tuple.
# c_only/ builds lookup_c in a project that enables C alone.
cmake_minimum_required(VERSION 3.20)
project(isoplane_examples LANGUAGES C CXX)

find_package(isoplane 0.3 REQUIRED)

add_executable(lookup_cpp lookup.cpp)
target_compile_features(lookup_cpp PRIVATE cxx_std_17)
target_link_libraries(lookup_cpp PRIVATE isoplane::runtime)

add_executable(lookup_c lookup.c)
set_target_properties(lookup_c PROPERTIES C_STANDARD 99 C_STANDARD_REQUIRED ON C_EXTENSIONS OFF)
target_link_libraries(lookup_c PRIVATE isoplane::runtime)

# SPDX-License-Identifier: BSD-3-Clause
# A C program in a project without C++: the installed isoplane::runtime names everything its link
# needs (for a static libisoplane, the C++ standard library too), so no C++ compiler is enabled.
#   cmake -S examples/c_only -B build-c-only -DCMAKE_PREFIX_PATH=<prefix> && cmake --build build-c-only
cmake_minimum_required(VERSION 3.20)
project(isoplane_c_only_example LANGUAGES C)

find_package(isoplane 0.3 REQUIRED)

add_executable(lookup_c_only ${CMAKE_CURRENT_SOURCE_DIR}/../lookup.c)
set_target_properties(lookup_c_only PROPERTIES C_STANDARD 99 C_STANDARD_REQUIRED ON C_EXTENSIONS OFF)
target_link_libraries(lookup_c_only PRIVATE isoplane::runtime)

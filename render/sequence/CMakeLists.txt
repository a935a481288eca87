# SPDX-License-Identifier: BSD-3-Clause
# Frame sequences: views times isovalues, views files, file name patterns, the frame writer.
add_library(isoplane_sequence STATIC ${CMAKE_CURRENT_LIST_DIR}/frame_sequence.cpp)
target_include_directories(isoplane_sequence PUBLIC ${PROJECT_SOURCE_DIR})
find_package(Threads REQUIRED)
target_link_libraries(isoplane_sequence PUBLIC isoplane_render isoplane_runtime Threads::Threads)

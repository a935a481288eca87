# SPDX-License-Identifier: BSD-3-Clause
# Each on-disk format lives in its own folder with its SPEC.md, reader and writer.
# file_io: whole-file reads and atomic writes, shared by every writer.
add_library(isoplane_file_io STATIC file_io.cpp)
target_include_directories(isoplane_file_io PUBLIC ${PROJECT_SOURCE_DIR})
add_subdirectory(table)
add_subdirectory(volume)
add_subdirectory(image)

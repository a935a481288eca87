# SPDX-License-Identifier: BSD-3-Clause
# Image files: PNG (written by png_deflate.cpp, read through libpng), and the raw float RGBA format of SPEC.md.
add_library(isoplane_image STATIC
  png_write.cpp
  png_deflate.cpp
  png_read.cpp
  raw_rgba.cpp)
target_include_directories(isoplane_image PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(isoplane_image PUBLIC PNG::PNG isoplane_file_io PRIVATE ZLIB::ZLIB)

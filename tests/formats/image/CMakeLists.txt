# SPDX-License-Identifier: BSD-3-Clause
# Tests of the image files (formats/image/): PNG and raw float RGBA.
isoplane_add_test(test_image_io SOURCES image_io_test.cpp LIBS isoplane_image PNG::PNG)
isoplane_add_test(png_deflate_test SOURCES png_deflate_test.cpp LIBS isoplane_image ZLIB::ZLIB)

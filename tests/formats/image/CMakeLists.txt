# SPDX-License-Identifier: BSD-3-Clause
# Tests of the image files (formats/image/): PNG and raw float RGBA.
isoplane_add_test(test_image_io SOURCES image_io_test.cpp LIBS isoplane_image PNG::PNG)
isoplane_add_test(png_deflate_test SOURCES png_deflate_test.cpp LIBS isoplane_image ZLIB::ZLIB)
# The raw float RGBA file's bytes, built by hand.
isoplane_add_test(formats_image_raw_rgba_test SOURCES raw_rgba_test.cpp LIBS isoplane_image)

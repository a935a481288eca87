# SPDX-License-Identifier: BSD-3-Clause
# Tests of the camera (render/camera/): the orthographic camera, its visibility order, its cell
# projection table, markers and footprints.
isoplane_add_test(render_camera_test
  SOURCES camera_test.cpp projection_table_test.cpp perspective_test.cpp
  LIBS isoplane_render)

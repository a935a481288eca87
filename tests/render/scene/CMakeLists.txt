# SPDX-License-Identifier: BSD-3-Clause
# Tests of the scene tuples (render/scene/): tablegen's subset writer and the renderer accepting
# the scene table in place of the full table.
isoplane_add_test(scene_table_test
  SOURCES scene_tuples_test.cpp
  LIBS isoplane_scene isoplane_tablegen)

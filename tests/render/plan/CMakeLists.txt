# SPDX-License-Identifier: BSD-3-Clause
# Tests of the frame plan (render/plan/): its pure functions' contracts.
isoplane_add_test(render_plan_test
  SOURCES frame_plan_test.cpp frame_steps_test.cpp perspective_blocks_test.cpp ../test_tables.cpp
  LIBS isoplane_render isoplane_tablegen)

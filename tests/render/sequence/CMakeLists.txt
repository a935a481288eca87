# SPDX-License-Identifier: BSD-3-Clause
# Tests of the frame sequences (render/sequence/).
isoplane_add_test(render_sequence_test
  SOURCES frame_sequence_test.cpp
  LIBS isoplane_sequence)

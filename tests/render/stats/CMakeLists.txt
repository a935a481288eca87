# SPDX-License-Identifier: BSD-3-Clause
# Tests of render/stats/: the statistics generated from their list.
isoplane_add_test(render_stats_test SOURCES render_stats_test.cpp LIBS isoplane_render_stats)

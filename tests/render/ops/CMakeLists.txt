# SPDX-License-Identifier: BSD-3-Clause
# Tests of the compositing operators (render/ops/) and of a third operator through its row.
isoplane_add_test(render_ops_test
  SOURCES operator_test.cpp over_test.cpp over_resolve_test.cpp
  LIBS isoplane_render)
# The operator list read by the names, the option parser and the band kernel.
isoplane_add_test(render_ops_operators_test
  SOURCES operators_test.cpp
  LIBS isoplane_cli isoplane_render isoplane_tablegen)

# SPDX-License-Identifier: BSD-3-Clause
# The stability suite (hard cases through the whole pipeline: table look-up,
# quantization, renderer, reference, metrics). Tables are generated in-process, so no table set is
# needed; the stent case skips cleanly when ../shared/data is absent. Also run under ASan and UBSan
# by scripts/sanitize.sh.
isoplane_add_test(hardcases_test
  SOURCES hardcase_support.cpp ${PROJECT_SOURCE_DIR}/tests/render/test_tables.cpp ambiguous_test.cpp planes_test.cpp precision_test.cpp range_test.cpp
  LIBS isoplane_render isoplane_reference isoplane_metrics isoplane_tablegen isoplane_volume)

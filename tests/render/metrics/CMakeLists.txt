# SPDX-License-Identifier: BSD-3-Clause
# Tests of the image metrics (render/metrics/).
isoplane_add_test(test_metrics SOURCES metrics_test.cpp LIBS isoplane_metrics)

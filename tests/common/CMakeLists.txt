# SPDX-License-Identifier: BSD-3-Clause
# Tests of common/: the thread pool.
isoplane_add_test(common_parallel_test SOURCES parallel_test.cpp LIBS isoplane_parallel)
isoplane_add_test(common_json_test SOURCES json_test.cpp LIBS isoplane_json)

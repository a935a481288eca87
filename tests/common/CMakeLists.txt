# SPDX-License-Identifier: BSD-3-Clause
# Tests of common/: the thread pool.
isoplane_add_test(common_parallel_test SOURCES parallel_test.cpp LIBS isoplane_parallel)
# The vector types, once with the target's backend and once with the plain C++ one forced.
isoplane_add_test(common_simd_test SOURCES simd_test.cpp LIBS isoplane_parallel)
isoplane_add_test(common_simd_scalar_test SOURCES simd_test.cpp LIBS isoplane_parallel)
target_compile_definitions(common_simd_scalar_test PRIVATE ISOPLANE_SIMD_SCALAR)
isoplane_add_test(common_json_test SOURCES json_test.cpp LIBS isoplane_json)

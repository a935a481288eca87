# SPDX-License-Identifier: BSD-3-Clause
# Header-only helpers below every other layer, standard library and POSIX only: the thread pool,
# huge-page memory, the uninitialized large arrays built on it, and the 128-bit vector types
# (simd.h, SSE4.1 or plain C++).
add_library(isoplane_parallel INTERFACE)
target_include_directories(isoplane_parallel INTERFACE ${PROJECT_SOURCE_DIR})
target_link_libraries(isoplane_parallel INTERFACE Threads::Threads)

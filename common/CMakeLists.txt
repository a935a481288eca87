# SPDX-License-Identifier: BSD-3-Clause
# Header-only helpers below every other layer, standard library and POSIX only: the thread pool,
# huge-page memory, the uninitialized large arrays built on it, and the 128-bit vector types
# (simd.h, SSE4.1 or plain C++).
add_library(isoplane_parallel INTERFACE)
target_include_directories(isoplane_parallel INTERFACE ${PROJECT_SOURCE_DIR})
target_link_libraries(isoplane_parallel INTERFACE Threads::Threads)
# The JSON writer of the tools and of the renderer's statistics (common/json.h).
add_library(isoplane_json STATIC ${CMAKE_CURRENT_SOURCE_DIR}/json.cpp)
target_include_directories(isoplane_json PUBLIC ${PROJECT_SOURCE_DIR})

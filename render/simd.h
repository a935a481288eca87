// SPDX-License-Identifier: BSD-3-Clause
// The SIMD instruction set of the renderer's inner loops: SSE4.1, part of x86-64-v2, the
// minimum the build targets by default (ISOPLANE_ARCH in CMakeLists.txt). The runtime's look-up
// has a plain C++ path for other machines; the renderer has none, so a build without SSE4.1
// stops here with the reason instead of failing deep inside an intrinsic.
#pragma once

#if defined(__SSE4_1__)
#include <smmintrin.h>
#else
#error "render/ needs SSE4.1: build for x86-64 with -DISOPLANE_ARCH=x86-64-v2 (the default) or newer"
#endif

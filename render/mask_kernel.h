// SPDX-License-Identifier: BSD-3-Clause
// Which build of the coverage masks' kernel the coverage composite runs: the x86-64-v2 one
// (render/fragment_masks.h, 128-bit vectors) or, on a CPU with AVX2, the one with one pixel's 16
// sub-samples per 256-bit vector (render/fragment_masks_avx2.h). Both give every mask bit for bit,
// so the choice changes the speed only, never an image: it is made once per process from the CPU
// (__builtin_cpu_supports), and tests and benchmarks may set it to compare the two.
#pragma once

#include "common/simd.h"

// The AVX2 kernel is compiled where the compiler can target AVX2 in a function of its own
// (GCC's and Clang's target attribute) and the vector backend is SSE4.1's.
#if defined(__GNUC__) && defined(__x86_64__) && ISOPLANE_SIMD_SSE41
#define ISOPLANE_MASKS_AVX2 1
#else
#define ISOPLANE_MASKS_AVX2 0
#endif

namespace isoplane {

enum class MaskKernel { Baseline, Avx2 };

// Whether this build and CPU run kernel k (Baseline always).
bool maskKernelRuns(MaskKernel k);

// The kernel composites use from now on: AVX2 where it runs, unless ISOPLANE_MASK_KERNEL=baseline
// was set at start-up or setMaskKernel chose otherwise. Read once per band.
MaskKernel maskKernel();

// Chooses the kernel; one that does not run here (maskKernelRuns) selects Baseline. Returns the
// kernel selected. For tests and benchmarks: images are the same with either.
MaskKernel setMaskKernel(MaskKernel k);

// "baseline" or "avx2".
const char* maskKernelName(MaskKernel k);

}  // namespace isoplane

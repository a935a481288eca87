// SPDX-License-Identifier: BSD-3-Clause
// Which build of the coverage masks' kernel the coverage composite runs: the x86-64-v2 one
// (render/fragment_masks.h, 128-bit vectors), on a CPU with AVX2 the one with one pixel's 16
// sub-samples per 256-bit vector (render/fragment_masks_avx2.h), or, when asked for, on a CPU with
// AVX-512BW and AVX-512VL that one with its compares made into a mask register
// (render/fragment_masks_avx512.h): it saves 3 instructions a tested pixel but, as GCC 12
// allocates its registers, costs more a footprint row (docs/design/cpu-kernels.md), so it is not
// the default. All give every mask bit for bit, so the choice changes the speed only, never an
// image: it is made once per process from the CPU (__builtin_cpu_supports), and tests and
// benchmarks may set it to compare them.
#pragma once

#include "common/simd.h"

// The AVX2 kernel is compiled where the compiler can target AVX2 in a function of its own
// (GCC's and Clang's target attribute) and the vector backend is SSE4.1's.
#if defined(__GNUC__) && defined(__x86_64__) && ISOPLANE_SIMD_SSE41
#define ISOPLANE_MASKS_AVX2 1
#else
#define ISOPLANE_MASKS_AVX2 0
#endif

// The AVX-512 kernel is compiled where the AVX2 one is (the same target attribute).
#define ISOPLANE_MASKS_AVX512 ISOPLANE_MASKS_AVX2

namespace isoplane {

// In order of the instructions they need: a kernel runs only where the one before it does.
enum class MaskKernel { Baseline, Avx2, Avx512 };

// Whether this build and CPU run kernel k (Baseline always).
bool maskKernelRuns(MaskKernel k);

// The kernel composites use from now on: AVX2 where it runs, unless ISOPLANE_MASK_KERNEL
// (baseline, avx2 or avx512) named another at start-up or setMaskKernel chose otherwise. Read
// once per band.
MaskKernel maskKernel();

// Chooses the kernel; one that does not run here (maskKernelRuns) selects the widest narrower one
// that does. Returns the kernel selected. For tests and benchmarks: images are the same with any.
MaskKernel setMaskKernel(MaskKernel k);

// "baseline", "avx2" or "avx512".
const char* maskKernelName(MaskKernel k);

}  // namespace isoplane

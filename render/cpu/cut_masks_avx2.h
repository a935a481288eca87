// SPDX-License-Identifier: BSD-3-Clause
// The cut fragments' masks (FragmentCut::mask, render/cutaway.h) for CPUs with AVX2, and the
// coverage composite's first pass over a cut fragment with them. Internal to the renderer.
//
// Why. A cell the cut-away's boundary crosses tests, per footprint pixel, its 16 sub-samples
// against each half-space left in its cut; the 128-bit test takes a row of four sub-samples per
// vector, four rows one after the other, out of line. Here a pixel's 16 sub-samples are two
// 256-bit vectors, and the test is inlined into the AVX2 mask kernel's loop
// (render/fragment_masks_avx2.h). Every lane does FragmentCut::mask's float operations in its
// order ((col - ou) + (2 i + 1) / 8, (row - ov) + (2 j + 1) / 8, then (base + du su) + dv sv <= 0;
// the build contracts no product into a fused multiply-add), so every mask is the same bits
// (tests/render/cpu/cut_masks_avx2_test.cpp compares the two).
// Compiled for AVX2 by the target attribute alone: a caller must be a function with the same
// target, reached only where maskKernelRuns(MaskKernel::Avx2) (render/mask_kernel.h).
#pragma once

#include <cstdint>

#include "render/cutaway.h"
#include "render/fragment_masks_avx2.h"
#include "render/mask_kernel.h"

#if ISOPLANE_MASKS_AVX2
#include <immintrin.h>

namespace isoplane {
ISOPLANE_SIMD_KERNELS_BEGIN

// cut.mask(row, col), bit for bit.
[[gnu::always_inline, gnu::target("avx2")]] inline uint32_t cutMaskAvx2(const FragmentCut& cut, int row, int col) {
    if (cut.none) return 0;
    const uint32_t shown = cut.exposed ? cut.exposed[row * cut.exposed_stride + col] : 0xFFFFu;
    if (cut.count == 0 || shown == 0) return shown;
    // Lane i + 4 j of a pixel's sub-samples: rows j = 0, 1 in lo, j = 2, 3 in hi.
    const __m256 su = _mm256_add_ps(_mm256_set1_ps(float(col) - cut.ou),
                                    _mm256_setr_ps(0.125f, 0.375f, 0.625f, 0.875f, 0.125f, 0.375f, 0.625f, 0.875f));
    const __m256 down = _mm256_set1_ps(float(row) - cut.ov);
    const __m256 sv_lo = _mm256_add_ps(down, _mm256_setr_ps(0.125f, 0.125f, 0.125f, 0.125f, 0.375f, 0.375f, 0.375f, 0.375f));
    const __m256 sv_hi = _mm256_add_ps(down, _mm256_setr_ps(0.625f, 0.625f, 0.625f, 0.625f, 0.875f, 0.875f, 0.875f, 0.875f));
    const __m256 zero = _mm256_setzero_ps();
    __m256 keep_lo = _mm256_castsi256_ps(_mm256_set1_epi32(-1)), keep_hi = keep_lo;
    for (int k = 0; k < cut.count; ++k) {
        const __m256 across = _mm256_add_ps(_mm256_set1_ps(cut.base[k]), _mm256_mul_ps(_mm256_set1_ps(cut.du[k]), su));
        const __m256 dv = _mm256_set1_ps(cut.dv[k]);
        keep_lo = _mm256_and_ps(keep_lo, _mm256_cmp_ps(zero, _mm256_add_ps(across, _mm256_mul_ps(dv, sv_lo)), _CMP_GE_OQ));
        keep_hi = _mm256_and_ps(keep_hi, _mm256_cmp_ps(zero, _mm256_add_ps(across, _mm256_mul_ps(dv, sv_hi)), _CMP_GE_OQ));
    }
    const uint32_t m = uint32_t(_mm256_movemask_ps(keep_lo)) | uint32_t(_mm256_movemask_ps(keep_hi)) << 8;
    return shown & m;
}

// listAddingPixelsAvx2's visitor (render/fragment_masks_avx2.h) for a cut fragment: each
// pixel's mask kept at the sub-samples cut keeps (with no half-space left, a back side's
// exposure alone), listed as the 128-bit composite's pass over a cut fragment lists it. A type
// rather than a lambda: its call must carry the AVX2 target to inline cutMaskAvx2.
struct CutAddingPixels {
    const FragmentCut& cut;
    const uint16_t* coverage;
    int64_t first, W;
    uint32_t* listed;
    size_t n = 0;  // pointer-sized: no sign extension a pixel
    [[gnu::always_inline, gnu::target("avx2")]] void operator()(int rr, int cc, uint32_t m) {
        m &= cut.count ? cutMaskAvx2(cut, rr, cc) : cut.exposed[rr * cut.exposed_stride + cc];
        const uint32_t add = m & ~uint32_t(coverage[first + rr * W + cc]);
        listed[n] = add << 8 | uint32_t(rr * 16 + cc);
        n += add != 0;
    }
};

// listAddingPixelsAvx2 of a cut fragment (CutAddingPixels). Returns how many were listed.
[[gnu::always_inline, gnu::target("avx2")]] inline int listCutAddingPixelsAvx2(
    const FragmentViewConstants& vc, const FragmentShape& s, float rho, int K, float fu, float fv, const int clip[4],
    const FragmentCut& cut, const uint16_t* coverage, int64_t first, int64_t W, uint32_t* listed) {
    int rect[4];
    CutAddingPixels visit{cut, coverage, first, W, listed};
    forFragmentMasksAvx2(vc, s, rho, K, fu, fv, clip, rect, visit);
    return int(visit.n);
}

ISOPLANE_SIMD_KERNELS_END
}  // namespace isoplane

#endif

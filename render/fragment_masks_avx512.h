// SPDX-License-Identifier: BSD-3-Clause
// forFragmentMasks (render/fragment_masks.h) for CPUs with AVX-512BW and AVX-512VL: the AVX2
// kernel's 16-lane slab vectors (render/fragment_masks_avx2.h, the same sums), with a pixel's
// 16 compares made straight into a mask register (vpcmpw): the lanes inside are those whose
// signed maximum does not exceed the bound, so the mask is the compare's 16 bits, with neither
// the pack, the byte sign mask nor the inversion the AVX2 kernel makes it with; BMI's and-not
// joins it with the pixel's coverage.
// Compiled for these extensions by the target attribute alone: a caller must be a function with
// the same target, reached only where maskKernelRuns(MaskKernel::Avx512) (render/mask_kernel.h).
#pragma once

#include "render/fragment_masks_avx2.h"
#include "render/mask_kernel.h"

#if ISOPLANE_MASKS_AVX512
#include <immintrin.h>

// The target of the AVX-512 kernel and of the functions that inline it.
#define ISOPLANE_AVX512_TARGET "avx2,bmi,bmi2,avx512f,avx512bw,avx512vl"

namespace isoplane {
ISOPLANE_SIMD_KERNELS_BEGIN

// As forFragmentMasksAvx2: the same visits with the same masks in the same order.
template <class Visit>
[[gnu::always_inline, gnu::target(ISOPLANE_AVX512_TARGET)]] inline void forFragmentMasksAvx512(
    const FragmentViewConstants& vc, const FragmentShape& s, float rho, int K, float fu, float fv, const int clip[4],
    int rect[4], Visit&& visit) {
    FragmentStart at;
    if (!fragmentStart(vc, s, rho, K, fu, fv, clip, rect, at)) return;
    SlabLanes16 l = slabLanes16(s, at.start);
    for (int row = at.first_row; row <= at.last_row; ++row) {
        __m256i x = l.lanes[0], y = l.lanes[1], z = l.lanes[2];
        for (int col = at.first_col; col <= at.last_col; ++col) {
            const __mmask16 inside = _mm256_cmple_epi16_mask(_mm256_max_epi16(_mm256_max_epi16(x, y), z), l.outside_above);
            visit(row, col, uint32_t(inside));
            x = _mm256_add_epi16(x, l.dcol[0]), y = _mm256_add_epi16(y, l.dcol[1]), z = _mm256_add_epi16(z, l.dcol[2]);
        }
        for (int k = 0; k < 3; ++k) l.lanes[k] = _mm256_add_epi16(l.lanes[k], l.drow[k]);
    }
}

// listAddingPixelsAvx2 with these masks: the same list.
[[gnu::always_inline, gnu::target(ISOPLANE_AVX512_TARGET)]] inline int listAddingPixelsAvx512(
    const FragmentViewConstants& vc, const FragmentShape& s, float rho, int K, float fu, float fv, const int clip[4],
    const uint16_t* coverage, int64_t first, int64_t W, uint32_t* listed) {
    int rect[4];
    AddingPixelList list{coverage, first, W, listed};
    forFragmentMasksAvx512(vc, s, rho, K, fu, fv, clip, rect, list);
    return int(list.n);
}

ISOPLANE_SIMD_KERNELS_END
}  // namespace isoplane

#endif

// SPDX-License-Identifier: BSD-3-Clause
// forFragmentMasks (render/fragment_masks.h) for CPUs with AVX2: one pixel's 16 sub-samples per
// 256-bit vector, lane i + 4 j the mask's bit, so a pixel's test is two maxima, one compare and
// the mask's extraction for all 16 where the 128-bit kernel needs two of each, and the rows' and
// columns' steps fit in registers. Every lane does the 128-bit kernel's arithmetic: the slab
// values are sums of the same terms in 16-bit wrapping arithmetic (in which the order of the
// terms does not matter), compared in the same biased form, so every mask is the same bits
// (tests/render/fragment_masks_avx2_test.cpp compares the two on random and edge-valued shapes).
// Compiled for AVX2 by the target attribute alone: a caller must be a function with the same
// target, reached only where maskKernelRuns(MaskKernel::Avx2) (render/mask_kernel.h).
#pragma once

#include "render/fragment_masks.h"
#include "render/mask_kernel.h"

#if ISOPLANE_MASKS_AVX2
#include <immintrin.h>

namespace isoplane {
ISOPLANE_SIMD_KERNELS_BEGIN

// A fragment's 16-lane slab vectors (lane i + 4 j: sub-sample (i, j) at ((2i + 1) / 8, (2j + 1) / 8)
// of the pixel): slab k's values at the first pixel visited, start_k + g8_k (2i + 1) + h8_k (2j + 1),
// its steps per column g_k and per row h_k, and the biased bound above which a lane is outside.
// Shared by the AVX2 kernel and the AVX-512 one (render/fragment_masks_avx512.h), which differ only
// in how a pixel's 16 compares become its mask.
struct SlabLanes16 {
    __m256i lanes[3], dcol[3], drow[3], outside_above;
};

[[gnu::always_inline, gnu::target("avx2")]] inline SlabLanes16 slabLanes16(const FragmentShape& s, __m128i start) {
    SlabLanes16 l;
    const __m256i odd_i = _mm256_setr_epi16(1, 3, 5, 7, 1, 3, 5, 7, 1, 3, 5, 7, 1, 3, 5, 7);
    const __m256i odd_j = _mm256_setr_epi16(1, 1, 1, 1, 3, 3, 3, 3, 5, 5, 5, 5, 7, 7, 7, 7);
    const __m128i start_k[3] = {start, _mm_srli_si128(start, 2), _mm_srli_si128(start, 4)};
    for (int k = 0; k < 3; ++k) {
        l.lanes[k] = _mm256_add_epi16(
            _mm256_broadcastw_epi16(start_k[k]),
            _mm256_add_epi16(_mm256_mullo_epi16(_mm256_set1_epi16(s.slab_g8[k]), odd_i),
                             _mm256_mullo_epi16(_mm256_set1_epi16(s.slab_h8[k]), odd_j)));
        l.dcol[k] = _mm256_set1_epi16(s.slab_g[k]);
        l.drow[k] = _mm256_set1_epi16(s.slab_h[k]);
    }
    l.outside_above = _mm256_set1_epi16(int16_t(uint16_t(s.slab_width) + 0x8000u));
    return l;
}

// As forFragmentMasks of the view whose constants vc holds: the same visits with the same masks
// in the same order.
template <class Visit>
[[gnu::always_inline, gnu::target("avx2")]] inline void forFragmentMasksAvx2(const FragmentViewConstants& vc,
                                                                             const FragmentShape& s, float rho, int K,
                                                                             float fu, float fv, const int clip[4],
                                                                             int rect[4], Visit&& visit) {
    FragmentStart at;
    if (!fragmentStart(vc, s, rho, K, fu, fv, clip, rect, at)) return;
    SlabLanes16 l = slabLanes16(s, at.start);
    for (int row = at.first_row; row <= at.last_row; ++row) {
        __m256i x = l.lanes[0], y = l.lanes[1], z = l.lanes[2];
        for (int col = at.first_col; col <= at.last_col; ++col) {
            const __m256i outside = _mm256_cmpgt_epi16(_mm256_max_epi16(_mm256_max_epi16(x, y), z), l.outside_above);
            const __m128i bytes = _mm_packs_epi16(_mm256_castsi256_si128(outside), _mm256_extracti128_si256(outside, 1));
            visit(row, col, uint32_t(_mm_movemask_epi8(bytes)) ^ kCoverageFull);
            x = _mm256_add_epi16(x, l.dcol[0]), y = _mm256_add_epi16(y, l.dcol[1]), z = _mm256_add_epi16(z, l.dcol[2]);
        }
        for (int k = 0; k < 3; ++k) l.lanes[k] = _mm256_add_epi16(l.lanes[k], l.drow[k]);
    }
}

// The coverage composite's first pass over a fragment (render/cpu/composite_coverage.h), as a
// visitor of either 16-lane kernel: each visited pixel whose mask adds a sub-sample to
// coverage[first + row * W + col] listed as one word, the added sub-samples above row << 4 | col,
// in visiting order, with no branch on the mask; n counts them.
struct AddingPixelList {
    const uint16_t* coverage;
    int64_t first, W;
    uint32_t* listed;
    size_t n = 0;  // pointer-sized: no sign extension a pixel
    [[gnu::always_inline]] void operator()(int rr, int cc, uint32_t m) {
        const uint32_t add = m & ~uint32_t(coverage[first + rr * W + cc]);
        listed[n] = add << 8 | uint32_t(rr * 16 + cc);  // cc < 16: rr << 4 | cc
        n += add != 0;
    }
    // A listed word's footprint row, column and added sub-samples.
    static int64_t row(uint32_t word) { return (word >> 4) & 15; }
    static int64_t col(uint32_t word) { return word & 15; }
    static uint32_t added(uint32_t word) { return word >> 8; }
};

// AddingPixelList with the pixel's position above its added sub-samples, added | (row << 4 |
// col) << 16: the position advances as the pixels do, where the added mask would be shifted for
// every pixel tested, and the word exceeds the position alone just where it adds a sub-sample.
struct AddingPixelWords {
    const uint16_t* coverage;
    int64_t first, W;
    uint32_t* listed;
    size_t n = 0;
    [[gnu::always_inline]] void operator()(int rr, int cc, uint32_t m) {
        const uint32_t at = uint32_t(rr * 16 + cc) << 16;
        const uint32_t word = (m & ~uint32_t(coverage[first + rr * W + cc])) | at;
        listed[n] = word;
        n += at < word;
    }
    // A listed word's footprint row, column and added sub-samples.
    static int64_t row(uint32_t word) { return word >> 20; }
    static int64_t col(uint32_t word) { return (word >> 16) & 15; }
    static uint32_t added(uint32_t word) { return word & kCoverageFull; }
};

// The pass of List (AddingPixelList or AddingPixelWords) with these masks. Returns how many
// were listed.
template <class List = AddingPixelList>
[[gnu::always_inline, gnu::target("avx2")]] inline int listAddingPixelsAvx2(
    const FragmentViewConstants& vc, const FragmentShape& s, float rho, int K, float fu, float fv, const int clip[4],
    const uint16_t* coverage, int64_t first, int64_t W, uint32_t* listed) {
    int rect[4];
    List list{coverage, first, W, listed};
    forFragmentMasksAvx2(vc, s, rho, K, fu, fv, clip, rect, list);
    return int(list.n);
}

ISOPLANE_SIMD_KERNELS_END
}  // namespace isoplane

#endif

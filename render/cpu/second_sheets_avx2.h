// SPDX-License-Identifier: BSD-3-Clause
// The second-sheet ray test (render/cpu/second_sheets.h) for CPUs with AVX2: the candidate rays'
// plane points placed and their paths searched eight at a time (surfacePoints8,
// render/cpu/magnified_shading_avx2.h). Each ray's point is FragmentPoints::at's float operations
// in its lane, and its search surfacePoint's, so the sub-samples kept are the same bits
// (tests/render/cpu/second_sheets_avx2_test.cpp). Compiled for AVX2 by the target attribute
// alone: reached only where maskKernelRuns(MaskKernel::Avx2) (render/mask_kernel.h).
#pragma once

#include <cstdint>

#include "render/cpu/magnified_shading_avx2.h"
#include "render/cpu/second_sheets.h"

#if ISOPLANE_MASKS_AVX2
#include <immintrin.h>

namespace isoplane {
ISOPLANE_SIMD_KERNELS_BEGIN

namespace second_sheets_avx2 {
// A sub-sample's offset within its pixel along the mask's columns (bit b: column b & 3) and rows
// (b >> 2), as keepSubSamplesEnteringCell computes it: float(2 i + 1) * 0.125f.
constexpr float kColumnOffset[16] = {0.125f, 0.375f, 0.625f, 0.875f, 0.125f, 0.375f, 0.625f, 0.875f,
                                     0.125f, 0.375f, 0.625f, 0.875f, 0.125f, 0.375f, 0.625f, 0.875f};
constexpr float kRowOffset[16] = {0.125f, 0.125f, 0.125f, 0.125f, 0.375f, 0.375f, 0.375f, 0.375f,
                                  0.625f, 0.625f, 0.625f, 0.625f, 0.875f, 0.875f, 0.875f, 0.875f};
// The rays placed and searched together: enough to fill the lanes, few enough to stay in cache.
constexpr int kChunkRays = 64;
}  // namespace second_sheets_avx2

// keepSubSamplesEnteringCell, the same contract and the same bits.
[[gnu::target("avx2"), gnu::noinline]] inline void keepSubSamplesEnteringCellAvx2(const float v[8], float iso,
                                                                                 const FragmentPoints& points,
                                                                                 const int* cc, const int* rr,
                                                                                 uint32_t* bits, int n) {
    using namespace second_sheets_avx2;
    alignas(32) float u[kChunkRays + 8], w[kChunkRays + 8];  // the rays' screen offsets (at()'s u, v)
    int owner[kChunkRays], bit[kChunkRays];
    uint32_t kept[256];  // the most pixels of a footprint (planView's limit)
    for (int i = 0; i < n; ++i) kept[i] = 0;
    __m256 origin[3], col[3], row[3];
    for (int k = 0; k < 3; ++k)
        origin[k] = _mm256_set1_ps(points.origin[k]), col[k] = _mm256_set1_ps(points.col[k]),
        row[k] = _mm256_set1_ps(points.row[k]);
    int i = 0;
    uint32_t left = n > 0 ? bits[0] : 0;
    for (;;) {
        int m = 0;
        while (m < kChunkRays) {
            while (left == 0 && ++i < n) left = bits[i];
            if (left == 0) break;
            const int b = __builtin_ctz(left);
            left &= left - 1;
            owner[m] = i, bit[m] = b;
            u[m] = float(cc[i]) + kColumnOffset[b], w[m] = float(rr[i]) + kRowOffset[b];
            ++m;
        }
        if (m == 0) break;
        for (int r = m; r % 8 != 0; ++r) u[r] = u[m - 1], w[r] = w[m - 1];
        for (int r = 0; r < m; r += 8) {
            const __m256 ur = _mm256_load_ps(u + r), wr = _mm256_load_ps(w + r);
            __m256 p[3];
            for (int k = 0; k < 3; ++k)
                p[k] = _mm256_add_ps(_mm256_add_ps(origin[k], _mm256_mul_ps(ur, col[k])), _mm256_mul_ps(wr, row[k]));
            __m256 px, py, pz;
            const int found = surfacePoints8<kSecondSheetSteps>(v, iso, p[0], p[1], p[2], points.e, &px, &py, &pz);
            const int lanes = m - r < 8 ? m - r : 8;
            for (int l = 0; l < lanes; ++l) kept[owner[r + l]] |= uint32_t(found >> l & 1) << bit[r + l];
        }
        if (left == 0 && i >= n) break;
    }
    for (int j = 0; j < n; ++j) bits[j] = kept[j];
}

ISOPLANE_SIMD_KERNELS_END
}  // namespace isoplane

#endif  // ISOPLANE_MASKS_AVX2

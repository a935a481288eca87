// SPDX-License-Identifier: BSD-3-Clause
// The coverage composite's plane offsets eight cells at once, for CPUs with AVX2: planeOffsets4's
// operations (render/simd_plane_offsets.h) in the same order, one cell a lane of 256-bit vectors.
// The offsets are the coverage composite's largest per-cell cost beyond the masks (five sums over
// the cell's eight vertices and three divisions); twice the lanes do the same vertical work for
// twice the cells, and the transposes that bring the cells into lanes cost about the same per
// cell. Each lane makes the same IEEE operations on the same operands as planeOffsets4's, so
// every offset is planeOffset's float, bit for bit (tests/render/cpu/composite_coverage_offsets_avx2_test.cpp).
// Compiled for AVX2 by the target attribute alone: reached only where maskKernelRuns(MaskKernel::Avx2)
// (render/mask_kernel.h). Internal to the renderer.
#pragma once

#include "render/coverage.h"
#include "render/mask_kernel.h"

#if ISOPLANE_MASKS_AVX2
#include <immintrin.h>

namespace isoplane {
namespace offsets_avx2_detail {

// planeOffsets4's sum of eight lanes of partial sums, per lane: ((a0 + a4) + (a2 + a6)) + ((a1 + a5) + (a3 + a7)).
[[gnu::always_inline, gnu::target("avx2")]] inline __m256 sumAsPlaneOffset(const __m256 a[8]) {
    return _mm256_add_ps(_mm256_add_ps(_mm256_add_ps(a[0], a[4]), _mm256_add_ps(a[2], a[6])),
                         _mm256_add_ps(_mm256_add_ps(a[1], a[5]), _mm256_add_ps(a[3], a[7])));
}

// Lane c of rows[i] = in[c][i], for 8 floats at each of the eight in[c].
[[gnu::always_inline, gnu::target("avx2")]] inline void transposeEight(const float* const in[8], __m256 rows[8]) {
    __m256 r[8], t[8], s[8];
    for (int c = 0; c < 8; ++c) r[c] = _mm256_loadu_ps(in[c]);
    for (int h = 0; h < 2; ++h) {  // cells 0-3, then 4-7
        t[4 * h] = _mm256_unpacklo_ps(r[4 * h], r[4 * h + 1]), t[4 * h + 1] = _mm256_unpackhi_ps(r[4 * h], r[4 * h + 1]);
        t[4 * h + 2] = _mm256_unpacklo_ps(r[4 * h + 2], r[4 * h + 3]);
        t[4 * h + 3] = _mm256_unpackhi_ps(r[4 * h + 2], r[4 * h + 3]);
        s[4 * h] = _mm256_shuffle_ps(t[4 * h], t[4 * h + 2], _MM_SHUFFLE(1, 0, 1, 0));
        s[4 * h + 1] = _mm256_shuffle_ps(t[4 * h], t[4 * h + 2], _MM_SHUFFLE(3, 2, 3, 2));
        s[4 * h + 2] = _mm256_shuffle_ps(t[4 * h + 1], t[4 * h + 3], _MM_SHUFFLE(1, 0, 1, 0));
        s[4 * h + 3] = _mm256_shuffle_ps(t[4 * h + 1], t[4 * h + 3], _MM_SHUFFLE(3, 2, 3, 2));
    }
    for (int i = 0; i < 4; ++i) {
        rows[i] = _mm256_permute2f128_ps(s[i], s[i + 4], 0x20);
        rows[i + 4] = _mm256_permute2f128_ps(s[i], s[i + 4], 0x31);
    }
}

}  // namespace offsets_avx2_detail

// out[c] = planeOffset(*shape[c], value[c], iso[c]) for c < 8, bit for bit: value[c] points to
// a cell's 8 samples (vertex 4x + 2y + z, as CellWork::value). Out of line: its callers are not
// compiled for AVX2.
[[gnu::target("avx2"), gnu::noinline]] inline void planeOffsets8Avx2(const FragmentShape* const shape[8],
                                                                      const float* const value[8], const float iso[8],
                                                                      float out[8]) {
    using namespace offsets_avx2_detail;
    static_assert(offsetof(FragmentShape, slab_eps) == offsetof(FragmentShape, normal) + 3 * sizeof(float),
                  "a shape's normal and one more float: four floats in a row");
    // The normals, one component a vector: cells c and c + 4 in the two halves, transposed 4 x 4
    // within each half (the fourth row, the shapes' slab_eps, unused).
    __m256 q[4];
    for (int c = 0; c < 4; ++c)
        q[c] = _mm256_insertf128_ps(_mm256_castps128_ps256(_mm_loadu_ps(&shape[c]->normal[0])),
                                    _mm_loadu_ps(&shape[c + 4]->normal[0]), 1);
    const __m256 t0 = _mm256_unpacklo_ps(q[0], q[1]), t1 = _mm256_unpackhi_ps(q[0], q[1]);
    const __m256 t2 = _mm256_unpacklo_ps(q[2], q[3]), t3 = _mm256_unpackhi_ps(q[2], q[3]);
    const __m256 n0 = _mm256_shuffle_ps(t0, t2, _MM_SHUFFLE(1, 0, 1, 0));
    const __m256 n1 = _mm256_shuffle_ps(t0, t2, _MM_SHUFFLE(3, 2, 3, 2));
    const __m256 n2 = _mm256_shuffle_ps(t1, t3, _MM_SHUFFLE(1, 0, 1, 0));
    __m256 v[8];
    transposeEight(value, v);
    const __m256 iso8 = _mm256_loadu_ps(iso);
    // n.p_i, as planeOffset forms it: n1 * (0, 0, 1, 1) + n2 * (0, 1, 0, 1), plus n0 for x = 1.
    __m256 d[8];
    const float y_of[4] = {0, 0, 1, 1}, z_of[4] = {0, 1, 0, 1};
    for (int i = 0; i < 4; ++i) {
        d[i] = _mm256_add_ps(_mm256_mul_ps(n1, _mm256_set1_ps(y_of[i])), _mm256_mul_ps(n2, _mm256_set1_ps(z_of[i])));
        d[i + 4] = _mm256_add_ps(d[i], n0);
    }
    // Vertex i is marked when an edge from it changes side: above(i) != above(i ^ bit).
    __m256 above[8], m[8], md[8];
    for (int i = 0; i < 8; ++i) above[i] = _mm256_cmp_ps(v[i], iso8, _CMP_GT_OS);
    const __m256 one = _mm256_set1_ps(1.0f);
    for (int i = 0; i < 8; ++i) {
        const __m256 changes =
            _mm256_or_ps(_mm256_or_ps(_mm256_xor_ps(above[i], above[i ^ 1]), _mm256_xor_ps(above[i], above[i ^ 2])),
                         _mm256_xor_ps(above[i], above[i ^ 4]));
        m[i] = _mm256_and_ps(changes, one);
        md[i] = _mm256_mul_ps(m[i], d[i]);
    }
    __m256 dd[8], mv[8], mdv[8];
    for (int i = 0; i < 8; ++i)
        dd[i] = _mm256_mul_ps(md[i], d[i]), mv[i] = _mm256_mul_ps(m[i], v[i]), mdv[i] = _mm256_mul_ps(md[i], v[i]);
    const __m256 w = sumAsPlaneOffset(m), sd = sumAsPlaneOffset(md), sdd = sumAsPlaneOffset(dd);
    const __m256 sv = sumAsPlaneOffset(mv), sdv = sumAsPlaneOffset(mdv);
    const __m256 det = _mm256_sub_ps(_mm256_mul_ps(w, sdd), _mm256_mul_ps(sd, sd));
    const __m256 fitted = _mm256_cmp_ps(det, _mm256_mul_ps(_mm256_mul_ps(_mm256_set1_ps(1e-6f), w), w), _CMP_GT_OS);
    const __m256 slope = _mm256_div_ps(_mm256_sub_ps(_mm256_mul_ps(w, sdv), _mm256_mul_ps(sd, sv)), det);
    const __m256 rho =
        _mm256_div_ps(_mm256_sub_ps(iso8, _mm256_div_ps(_mm256_sub_ps(sv, _mm256_mul_ps(slope, sd)), w)), slope);
    // Finite: the magnitude's bits below those of infinity (simd::finiteLanes).
    const __m256i magnitude = _mm256_and_si256(_mm256_castps_si256(rho), _mm256_set1_epi32(0x7fffffff));
    const __m256 finite = _mm256_castsi256_ps(_mm256_cmpgt_epi32(_mm256_set1_epi32(0x7f800000), magnitude));
    const __m256 valid =
        _mm256_and_ps(_mm256_and_ps(fitted, _mm256_cmp_ps(slope, _mm256_setzero_ps(), _CMP_NEQ_UQ)), finite);
    // The tuples' offsets, and std::clamp(rho, tuple - shift, tuple + shift).
    const __m256 tuple = _mm256_setr_ps(shape[0]->rho, shape[1]->rho, shape[2]->rho, shape[3]->rho, shape[4]->rho,
                                        shape[5]->rho, shape[6]->rho, shape[7]->rho);
    const __m256 shift = _mm256_set1_ps(float(kPlaneShift));
    const __m256 lo = _mm256_sub_ps(tuple, shift), hi = _mm256_add_ps(tuple, shift);
    const __m256 clamped = _mm256_blendv_ps(_mm256_blendv_ps(rho, hi, _mm256_cmp_ps(rho, hi, _CMP_GT_OS)), lo,
                                            _mm256_cmp_ps(lo, rho, _CMP_GT_OS));
    _mm256_storeu_ps(out, _mm256_blendv_ps(tuple, clamped, valid));
}

}  // namespace isoplane

#endif

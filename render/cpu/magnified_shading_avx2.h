// SPDX-License-Identifier: BSD-3-Clause
// The per-ray kernels of magnified shading (render/cpu/magnified_shading.h) eight rays at a time,
// for CPUs with AVX2: surfacePoints4, planePoints4 and centralGradients4 with 256-bit vectors.
// Every lane does the float operations of the 128-bit kernel's lane, in the same order (no fused
// multiply-add: the target is AVX2 alone and the build turns contraction off), and the compares
// keep their NaN rules, so every point and gradient is the same bits; a ray's result depends on
// no other lane, so grouping rays by eight instead of four changes nothing
// (tests/render/cpu/magnified_shading_avx2_test.cpp). The crossing search is the largest part
// of a magnified opaque layer's shading and of the second-sheet test; eight lanes halve its
// instructions where a fragment has more than four rays. Compiled for AVX2 by the target
// attribute alone: reached only where maskKernelRuns(MaskKernel::Avx2) (render/mask_kernel.h).
#pragma once

#include "render/cpu/magnified_shading.h"
#include "render/mask_kernel.h"

#if ISOPLANE_MASKS_AVX2
#include <immintrin.h>

namespace isoplane {
ISOPLANE_SIMD_KERNELS_BEGIN

namespace magnified_avx2 {

// simd::greater, greaterEqual and select of eight lanes: _mm_cmpgt_ps and _mm_cmpge_ps are the
// ordered, signalling predicates (false where either is NaN); blendv reads the mask's sign bit.
[[gnu::always_inline, gnu::target("avx2")]] inline __m256 greater(__m256 a, __m256 b) {
    return _mm256_cmp_ps(a, b, _CMP_GT_OS);
}
[[gnu::always_inline, gnu::target("avx2")]] inline __m256 greaterEqual(__m256 a, __m256 b) {
    return _mm256_cmp_ps(a, b, _CMP_GE_OS);
}
[[gnu::always_inline, gnu::target("avx2")]] inline __m256 select(__m256 mask, __m256 b, __m256 a) {
    return _mm256_blendv_ps(a, b, mask);
}

// magnified_detail::clampUnit.
[[gnu::always_inline, gnu::target("avx2")]] inline __m256 clampUnit(__m256 x) {
    const __m256 zero = _mm256_setzero_ps(), one = _mm256_set1_ps(1.0f);
    return select(greater(x, one), one, select(greater(zero, x), zero, x));
}

// magnified_detail::trilinear4.
[[gnu::always_inline, gnu::target("avx2")]] inline __m256 trilinear8(const float v[8], __m256 x, __m256 y, __m256 z) {
    const __m256 c00 = _mm256_add_ps(_mm256_set1_ps(v[0]), _mm256_mul_ps(_mm256_set1_ps(v[1] - v[0]), z));
    const __m256 c01 = _mm256_add_ps(_mm256_set1_ps(v[2]), _mm256_mul_ps(_mm256_set1_ps(v[3] - v[2]), z));
    const __m256 c10 = _mm256_add_ps(_mm256_set1_ps(v[4]), _mm256_mul_ps(_mm256_set1_ps(v[5] - v[4]), z));
    const __m256 c11 = _mm256_add_ps(_mm256_set1_ps(v[6]), _mm256_mul_ps(_mm256_set1_ps(v[7] - v[6]), z));
    const __m256 c0 = _mm256_add_ps(c00, _mm256_mul_ps(_mm256_sub_ps(c01, c00), y));
    const __m256 c1 = _mm256_add_ps(c10, _mm256_mul_ps(_mm256_sub_ps(c11, c10), y));
    return _mm256_add_ps(c0, _mm256_mul_ps(_mm256_sub_ps(c1, c0), x));
}

}  // namespace magnified_avx2

// surfacePoints4<kSteps> of eight rays (lanes of x, y, z), into (px, py, pz); returns the lanes
// that found a crossing (bit per lane).
template <int kSteps = kCrossingSteps>
[[gnu::always_inline, gnu::target("avx2")]] inline int surfacePoints8(const float v[8], float iso, __m256 x, __m256 y,
                                                                     __m256 z, const float e[3], __m256* px,
                                                                     __m256* py, __m256* pz) {
    using namespace magnified_avx2;
    const __m256 through[3] = {x, y, z}, zero = _mm256_setzero_ps(), one = _mm256_set1_ps(1.0f);
    const __m256 far = _mm256_set1_ps(1e30f), sign = _mm256_set1_ps(-0.0f);
    __m256 t0 = _mm256_xor_ps(far, sign), t1 = far;
    for (int k = 0; k < 3; ++k) {
        if (e[k] == 0) {
            const __m256 inside = _mm256_and_ps(greaterEqual(through[k], zero), greaterEqual(one, through[k]));
            t1 = select(inside, t1, _mm256_xor_ps(far, sign));
            continue;
        }
        const __m256 ek = _mm256_set1_ps(e[k]);
        const __m256 a = _mm256_div_ps(_mm256_xor_ps(through[k], sign), ek);
        const __m256 b = _mm256_div_ps(_mm256_sub_ps(one, through[k]), ek);
        const __m256 lo = select(greater(a, b), b, a), hi = select(greater(b, a), b, a);
        t0 = select(greater(lo, t0), lo, t0), t1 = select(greater(t1, hi), hi, t1);
    }
    const __m256 open = greater(t1, t0);
    const __m256 dt = _mm256_mul_ps(_mm256_sub_ps(t1, t0), _mm256_set1_ps(1.0f / float(kSteps)));
    const __m256 ex = _mm256_set1_ps(e[0]), ey = _mm256_set1_ps(e[1]), ez = _mm256_set1_ps(e[2]);
    const __m256 level = _mm256_set1_ps(iso);
    __m256 prev = zero, prev_t = t0, at_prev = zero, at_f = one, at_t = zero, found = zero;
    const int lanes_open = _mm256_movemask_ps(open);
    for (int i = 0; i <= kSteps && lanes_open != 0; ++i) {
        const __m256 t = _mm256_add_ps(t0, _mm256_mul_ps(_mm256_set1_ps(float(i)), dt));
        const __m256 f = _mm256_sub_ps(trilinear8(v, clampUnit(_mm256_add_ps(x, _mm256_mul_ps(t, ex))),
                                                  clampUnit(_mm256_add_ps(y, _mm256_mul_ps(t, ey))),
                                                  clampUnit(_mm256_add_ps(z, _mm256_mul_ps(t, ez)))),
                                       level);
        if (i > 0) {
            const __m256 crossing = _mm256_and_ps(_mm256_and_ps(open, greater(zero, prev)), greaterEqual(f, zero));
            const __m256 rising = _mm256_xor_ps(found, _mm256_or_ps(found, crossing));
            at_prev = select(rising, prev, at_prev), at_f = select(rising, f, at_f);
            at_t = select(rising, prev_t, at_t), found = _mm256_or_ps(found, rising);
            if (_mm256_movemask_ps(found) == lanes_open) break;
        }
        prev = f, prev_t = t;
    }
    const __m256 at = _mm256_add_ps(at_t, _mm256_mul_ps(dt, _mm256_div_ps(at_prev, _mm256_sub_ps(at_prev, at_f))));
    *px = select(found, clampUnit(_mm256_add_ps(x, _mm256_mul_ps(at, ex))), clampUnit(x));
    *py = select(found, clampUnit(_mm256_add_ps(y, _mm256_mul_ps(at, ey))), clampUnit(y));
    *pz = select(found, clampUnit(_mm256_add_ps(z, _mm256_mul_ps(at, ez))), clampUnit(z));
    return _mm256_movemask_ps(found);
}

// centralGradients4 at eight points (lanes of p) of an interior cell s, into g.
[[gnu::always_inline, gnu::target("avx2")]] inline void centralGradients8(const CellShadingSamples& s,
                                                                         const __m256 p[3], __m256 g[3]) {
    const __m256 one = _mm256_set1_ps(1.0f);
    const __m256 q[3] = {_mm256_sub_ps(one, p[0]), _mm256_sub_ps(one, p[1]), _mm256_sub_ps(one, p[2])};
    const int other[3][2] = {{1, 2}, {0, 2}, {0, 1}};
    for (int a = 0; a < 3; ++a) {
        const int j = other[a][0], k = other[a][1];
        const __m256 w[4] = {_mm256_mul_ps(q[j], q[k]), _mm256_mul_ps(q[j], p[k]), _mm256_mul_ps(p[j], q[k]),
                             _mm256_mul_ps(p[j], p[k])};
        __m256 t[4];
        for (int c = 0; c < 4; ++c)
            t[c] = _mm256_mul_ps(w[c], _mm256_add_ps(_mm256_mul_ps(q[a], _mm256_set1_ps(s.inner[a][c])),
                                                     _mm256_mul_ps(p[a], _mm256_set1_ps(s.outer[a][c]))));
        g[a] = _mm256_mul_ps(_mm256_set1_ps(0.5f),
                             _mm256_add_ps(_mm256_add_ps(t[0], t[1]), _mm256_add_ps(t[2], t[3])));
    }
}

// The central-difference gradients of interior cell s (s.interior) at the shaded points of rays
// [0, rays.n) of direction e (RealNormals::pointColors' points: where, the point of each ray), into
// g[k][i], eight rays at a time: rays [n, n rounded up to 8) are computed from rays.x[i] as they
// are, so that the caller's FragmentRays must hold readable values there (FragmentRays::pad).
[[gnu::target("avx2"), gnu::noinline]] inline void interiorGradients8(const CellShadingSamples& s,
                                                                     const FragmentRays& rays, const float e[3],
                                                                     PixelPoint where,
                                                                     float (*g)[FragmentRays::kMost]) {
    for (int i = 0; i < rays.n; i += 8) {
        const __m256 x = _mm256_loadu_ps(rays.x + i), y = _mm256_loadu_ps(rays.y + i), z = _mm256_loadu_ps(rays.z + i);
        __m256 p[3], gradient[3];
        if (where == PixelPoint::Plane) {
            p[0] = magnified_avx2::clampUnit(x), p[1] = magnified_avx2::clampUnit(y), p[2] = magnified_avx2::clampUnit(z);
        } else {
            surfacePoints8(s.v, s.iso, x, y, z, e, &p[0], &p[1], &p[2]);
        }
        centralGradients8(s, p, gradient);
        for (int k = 0; k < 3; ++k) _mm256_storeu_ps(g[k] + i, gradient[k]);
    }
}

// FragmentRays::add of the pixels pixel[0..n) of an image W pixels wide (pixel row r W + c),
// whose fragment's footprint starts at image column fu and row fv, each under its own mask own[i]
// (not 0), eight at a time, then FragmentRays::pad: the same points bit for bit (the row in
// double as OverComposite::shadePixels finds it, the centroid by maskCentroid, the point as
// FragmentPoints::at). rays must be empty; pixel indices below 2^31, and pixel readable
// up to n rounded up to eight (the lanes beyond n are computed, then overwritten by the padding).
[[gnu::target("avx2"), gnu::noinline]] inline void addImagePixels8(FragmentRays& rays, const FragmentPoints& points,
                                                                  const uint32_t* pixel, const uint32_t* own, int n,
                                                                  int W, int fu, int fv) {
    alignas(32) float cu[FragmentRays::kMost], cv[FragmentRays::kMost];
    for (int i = 0; i < n; ++i) maskCentroid(own[i], &cu[i], &cv[i]);
    const __m256d half = _mm256_set1_pd(0.5), inv_width = _mm256_set1_pd(1.0 / double(W));
    const __m256i width = _mm256_set1_epi32(W), first_col = _mm256_set1_epi32(fu), first_row = _mm256_set1_epi32(fv);
    __m256 origin[3], col[3], row[3];
    for (int k = 0; k < 3; ++k)
        origin[k] = _mm256_set1_ps(points.origin[k]), col[k] = _mm256_set1_ps(points.col[k]),
        row[k] = _mm256_set1_ps(points.row[k]);
    for (int i = 0; i < n; i += 8) {
        const __m256i index = _mm256_loadu_si256(reinterpret_cast<const __m256i*>(pixel + i));
        const __m128i row_lo = _mm256_cvttpd_epi32(
            _mm256_mul_pd(_mm256_add_pd(_mm256_cvtepi32_pd(_mm256_castsi256_si128(index)), half), inv_width));
        const __m128i row_hi = _mm256_cvttpd_epi32(
            _mm256_mul_pd(_mm256_add_pd(_mm256_cvtepi32_pd(_mm256_extracti128_si256(index, 1)), half), inv_width));
        const __m256i image_row = _mm256_set_m128i(row_hi, row_lo);
        const __m256i image_col = _mm256_sub_epi32(index, _mm256_mullo_epi32(image_row, width));
        const __m256 u = _mm256_add_ps(_mm256_cvtepi32_ps(_mm256_sub_epi32(image_col, first_col)), _mm256_load_ps(cu + i));
        const __m256 v = _mm256_add_ps(_mm256_cvtepi32_ps(_mm256_sub_epi32(image_row, first_row)), _mm256_load_ps(cv + i));
        float* const out[3] = {rays.x + i, rays.y + i, rays.z + i};
        for (int k = 0; k < 3; ++k)
            _mm256_storeu_ps(out[k], _mm256_add_ps(_mm256_add_ps(origin[k], _mm256_mul_ps(u, col[k])),
                                                   _mm256_mul_ps(v, row[k])));
    }
    rays.n = n;
    rays.pad();
}

ISOPLANE_SIMD_KERNELS_END
}  // namespace isoplane

#endif  // ISOPLANE_MASKS_AVX2

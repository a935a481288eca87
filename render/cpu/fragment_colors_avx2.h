// SPDX-License-Identifier: BSD-3-Clause
// The colours of up to eight fragments' real normals at once, for CPUs with AVX2: RealNormals::
// fragmentColor (render/cpu/real_normals.h) of front sides seen along the image's view, where it
// is central differences of the volume's own 8-bit samples shaded by headlights only
// (CentralShading). Per fragment the same float operations in the same order as the one-fragment
// form, one fragment a lane: the point of its plane nearest the cell's centre (realNormalVector),
// the differences' trilinear weighting (combineDifferences, whose horizontal adds add the same
// pairs as the sums below), the outward normal and its headlight bin (NormalShading::
// headlightColors4); no fused multiply-add (the build turns contraction off). A fragment's colour
// depends on no other lane. The one-fragment form costs about 230 instructions a shaded fragment
// (the differences' shuffles and conversions, the weighting, the square root and division of the
// shading), most of it per lane here. Compiled for AVX2 by the target attribute alone: reached
// only where maskKernelRuns(MaskKernel::Avx2) (render/mask_kernel.h). Internal to the renderer.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <cstring>

#include "render/central_gradient.h"
#include "render/cpu/band_context.h"
#include "render/mask_kernel.h"
#include "render/normal_shading.h"

#if ISOPLANE_MASKS_AVX2
#include <immintrin.h>

namespace isoplane {
ISOPLANE_SIMD_KERNELS_BEGIN

// What the lanes read of a fragment: its cell's central differences as differencesU8 makes them
// (per axis its 4 lo, then its 4 hi differences) and its plane n.x = rho. Every lane holds
// numbers, also one not set.
struct NormalLanes8 {
    alignas(16) int16_t diff[3][8][8];  // [axis][lane][difference]
    alignas(32) float plane[3][8];
    alignas(32) float rho[8];

    // The lanes of cells of the 8-bit volume data of dims samples, whose slices hold fewer than
    // 2^29 samples (the rows' offsets fit in 32 bits).
    [[gnu::target("avx2")]] NormalLanes8(const uint8_t* data, const std::array<size_t, 3>& dims)
        : data_(data), X_(dims[0]), XY_(dims[0] * dims[1]) {
        std::memset(diff, 0, sizeof diff), std::memset(plane, 0, sizeof plane), std::memset(rho, 0, sizeof rho);
        const int X = int(X_), XY = int(XY_);
        own_ = _mm_setr_epi32(0, XY, X, X + XY);
        ys_ = _mm_setr_epi32(-X, XY - X, 2 * X, 2 * X + XY);
        zs_ = _mm_setr_epi32(-XY, X - XY, 2 * XY, X + 2 * XY);
    }
    // Lane i: the interior cell w, plane normal n and offset rho. Each vector of four rows is one
    // gather (the rows' offsets are the volume's, made once).
    [[gnu::always_inline, gnu::target("avx2")]] void set(int i, const CellWork& w, const float n[3], float rho_) {
        const int* const start = reinterpret_cast<const int*>(data_ + (w.x + X_ * w.y + XY_ * w.z) - 1);
        __m128i d[3];
        central_detail::differencesOfRows(_mm_i32gather_epi32(start, own_, 1), _mm_i32gather_epi32(start, ys_, 1),
                                          _mm_i32gather_epi32(start, zs_, 1), d);
        for (int a = 0; a < 3; ++a) _mm_store_si128(reinterpret_cast<__m128i*>(diff[a][i]), d[a]);
        plane[0][i] = n[0], plane[1][i] = n[1], plane[2][i] = n[2], rho[i] = rho_;
    }

private:
    const uint8_t* data_;
    size_t X_, XY_;
    __m128i own_, ys_, zs_;  // the rows' offsets from sample (x - 1, y, z), differencesOfRows' order
};

// Whether a cell lies inside the volume's border, where centralDifferenceVector reads central
// differences (the same test), the volume's bounds taken once: a loop's vector stores may alias
// them.
struct InteriorCells {
    explicit InteriorCells(const std::array<size_t, 3>& dims) : x(dims[0] - 3), y(dims[1] - 3), z(dims[2] - 3) {}
    bool operator()(const CellWork& w) const { return size_t(w.x) - 1 < x && size_t(w.y) - 1 < y && size_t(w.z) - 1 < z; }
    size_t x, y, z;
};

namespace fragment_colors_detail {

// Axis a's eight differences of the eight lanes, one float vector a difference: the 8 x 8
// transpose of the lanes' 16-bit vectors, widened and converted (exact: integers below 2^9).
[[gnu::always_inline, gnu::target("avx2")]] inline void differenceLanes(const int16_t (*rows)[8], __m256 out[8]) {
    __m128i r[8], t[8], u[8];
    for (int i = 0; i < 8; ++i) r[i] = _mm_load_si128(reinterpret_cast<const __m128i*>(rows[i]));
    for (int i = 0; i < 4; ++i)
        t[2 * i] = _mm_unpacklo_epi16(r[2 * i], r[2 * i + 1]), t[2 * i + 1] = _mm_unpackhi_epi16(r[2 * i], r[2 * i + 1]);
    // u[0..3]: differences (0,1), (2,3), (4,5), (6,7) of lanes 0-3; u[4..7] those of lanes 4-7.
    for (int h = 0; h < 2; ++h) {
        const __m128i* s = t + 4 * h;
        u[4 * h] = _mm_unpacklo_epi32(s[0], s[2]), u[4 * h + 1] = _mm_unpackhi_epi32(s[0], s[2]);
        u[4 * h + 2] = _mm_unpacklo_epi32(s[1], s[3]), u[4 * h + 3] = _mm_unpackhi_epi32(s[1], s[3]);
    }
    for (int j = 0; j < 4; ++j) {
        out[2 * j] = _mm256_cvtepi32_ps(_mm256_cvtepi16_epi32(_mm_unpacklo_epi64(u[j], u[j + 4])));
        out[2 * j + 1] = _mm256_cvtepi32_ps(_mm256_cvtepi16_epi32(_mm_unpackhi_epi64(u[j], u[j + 4])));
    }
}

}  // namespace fragment_colors_detail

// The outward normals (-g_k / S_k, realNormalVector's) of the lanes of l, into n[k].
[[gnu::always_inline, gnu::target("avx2")]] inline void interiorNormals8(const NormalLanes8& l, const float inv_spacing[3],
                                                                        __m256 n[3]) {
    const __m256 one = _mm256_set1_ps(1.0f), zero = _mm256_setzero_ps(), half = _mm256_set1_ps(0.5f);
    __m256 plane[3], p[3], q[3];
    for (int k = 0; k < 3; ++k) plane[k] = _mm256_load_ps(l.plane[k]);
    const __m256 off = _mm256_sub_ps(_mm256_load_ps(l.rho),
                                     _mm256_mul_ps(half, _mm256_add_ps(_mm256_add_ps(plane[0], plane[1]), plane[2])));
    for (int k = 0; k < 3; ++k) {
        p[k] = _mm256_min_ps(one, _mm256_max_ps(zero, _mm256_add_ps(half, _mm256_mul_ps(off, plane[k]))));
        q[k] = _mm256_sub_ps(one, p[k]);
    }
    const int other[3][2] = {{1, 2}, {0, 2}, {0, 1}};
    const __m256 sign = _mm256_set1_ps(-0.0f);
    for (int a = 0; a < 3; ++a) {
        __m256 d[8];  // lo 0..3, hi 0..3
        fragment_colors_detail::differenceLanes(l.diff[a], d);
        const int j = other[a][0], k = other[a][1];
        const __m256 w[4] = {_mm256_mul_ps(q[j], q[k]), _mm256_mul_ps(q[j], p[k]), _mm256_mul_ps(p[j], q[k]),
                             _mm256_mul_ps(p[j], p[k])};
        __m256 t[4];
        for (int c = 0; c < 4; ++c)
            t[c] = _mm256_mul_ps(w[c], _mm256_add_ps(_mm256_mul_ps(q[a], d[c]), _mm256_mul_ps(p[a], d[4 + c])));
        const __m256 g = _mm256_mul_ps(half, _mm256_add_ps(_mm256_add_ps(t[0], t[1]), _mm256_add_ps(t[2], t[3])));
        n[a] = _mm256_mul_ps(_mm256_xor_ps(g, sign), _mm256_set1_ps(inv_spacing[a]));
    }
}

// All ones in the lanes of n (x, y, z) whose normal is not zero, a NaN lane's included.
[[gnu::target("avx2"), gnu::always_inline]] inline __m256 nonzeroNormals8(const __m256 n[3]) {
    const __m256 zero = _mm256_setzero_ps();
    return _mm256_or_ps(_mm256_or_ps(_mm256_cmp_ps(n[0], zero, _CMP_NEQ_UQ), _mm256_cmp_ps(n[1], zero, _CMP_NEQ_UQ)),
                        _mm256_cmp_ps(n[2], zero, _CMP_NEQ_UQ));
}

// The packed colours of the outward normals of n (x, y, z) in the lanes of valid into color[i],
// each lane NormalShading::color's operations (headlightColors4). shading.headlightOnly() must hold.
[[gnu::target("avx2"), gnu::always_inline]] inline void headlightColors8(const __m256 n[3], int valid, NormalShading& shading,
                                                                        uint32_t color[8]) {
    shading.headlightColors4(_mm256_castps256_ps128(n[0]), _mm256_castps256_ps128(n[1]), _mm256_castps256_ps128(n[2]),
                             valid & 15, color);
    if (valid >> 4)
        shading.headlightColors4(_mm256_extractf128_ps(n[0], 1), _mm256_extractf128_ps(n[1], 1),
                                 _mm256_extractf128_ps(n[2], 1), valid >> 4, color + 4);
}

// The packed colours of lanes [0, count) of l into color[i], where the normal is not zero (bit i
// of the result); a lane whose normal is zero takes the table's normal (realNormalVector), left to
// the caller.
[[gnu::target("avx2"), gnu::noinline]] inline int interiorColors8(const NormalLanes8& l, const float inv_spacing[3],
                                                                 NormalShading& shading, int count, uint32_t color[8]) {
    __m256 n[3];
    interiorNormals8(l, inv_spacing, n);
    const int valid = _mm256_movemask_ps(nonzeroNormals8(n)) & ((1 << count) - 1);
    headlightColors8(n, valid, shading, color);
    return valid;
}

// The packed colours of the kept outward normals (CellWork::shade, from SurfaceCells::normal) of
// work[cells[i]] for lanes i < count into color[i] where the normal is not zero (bit i of the
// result), each lane NormalShading::color's operations for its normal (headlightColors4): the
// colours keptColor gives. The normals are gathered; a zero one (the entry's colour, left to the
// caller) and a lane beyond count are shaded as (1, 0, 0), so that no lane divides zero by zero.
// shading.headlightOnly() must hold.
[[gnu::target("avx2"), gnu::always_inline]] inline int keptColors8(const CellWork* work, __m256i cells, int count,
                                                                  NormalShading& shading, uint32_t color[8]) {
    static_assert(sizeof(CellWork) % sizeof(float) == 0 && offsetof(CellWork, shade) % sizeof(float) == 0,
                  "a cell's normal as float indices from the work list");
    constexpr int kStride = int(sizeof(CellWork) / sizeof(float)), kShade = int(offsetof(CellWork, shade) / sizeof(float));
    const float* const base = reinterpret_cast<const float*>(work);
    const __m256 asked =
        _mm256_castsi256_ps(_mm256_cmpgt_epi32(_mm256_set1_epi32(count), _mm256_setr_epi32(0, 1, 2, 3, 4, 5, 6, 7)));
    const __m256i at = _mm256_add_epi32(_mm256_mullo_epi32(cells, _mm256_set1_epi32(kStride)), _mm256_set1_epi32(kShade));
    __m256 n[3];
    for (int k = 0; k < 3; ++k) n[k] = _mm256_mask_i32gather_ps(_mm256_setzero_ps(), base + k, at, asked, 4);
    const __m256 nonzero = nonzeroNormals8(n);
    n[0] = _mm256_blendv_ps(_mm256_set1_ps(1.0f), n[0], nonzero);
    const int valid = _mm256_movemask_ps(nonzero);
    headlightColors8(n, valid, shading, color);
    return valid;
}

ISOPLANE_SIMD_KERNELS_END
}  // namespace isoplane

#endif

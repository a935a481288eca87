// SPDX-License-Identifier: BSD-3-Clause
// The renderer's central-difference normals: at each of a cell's 8 corner samples the central
// difference of the samples along each axis (one-sided on the volume's border), interpolated
// trilinearly at a point of the cell. It is the smooth normal of VTK's contour filters and of
// volume renderers, continuous across cell faces, unlike the cell's own trilinear gradient.
// render/reference/central_gradient.cpp computes the same in double for the reference ray caster;
// tests/render compares the two.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <type_traits>

#include "common/simd.h"

namespace isoplane {
ISOPLANE_SIMD_KERNELS_BEGIN

namespace central_detail {

// Whether S's samples convert to int exactly and their differences to float exactly: then a
// sample less the first corner is the same float whichever way it is loaded.
template <class S>
constexpr bool kSmallInteger = std::is_integral_v<S> && sizeof(S) <= 2;

// The four samples p[0..3] less first, as floats (S a small integer type): the integer
// differences of the samples, as the element-wise loads compute them.
template <class S>
[[gnu::always_inline]] inline simd::f32x4 fourLessFirst(const S* p, int first) {
    if constexpr (std::is_same_v<S, uint8_t>) {
        // One 32-bit load on little-endian targets, widened to four lanes at once.
        const uint32_t bytes = uint32_t(p[0]) | uint32_t(p[1]) << 8 | uint32_t(p[2]) << 16 | uint32_t(p[3]) << 24;
        return simd::toFloat(simd::i32x4::fromBytes(bytes) - simd::i32x4::splat(first));
    } else {
        const simd::i32x4 v{int(p[0]), int(p[1]), int(p[2]), int(p[3])};
        return simd::toFloat(v - simd::i32x4::splat(first));
    }
}

// The samples around an interior cell, less its first corner, grouped per axis: the corners
// with axis coordinate 0 (near0) and 1 (near1), the samples one step before 0 and after 1; each
// vector over the other two coordinates (j, k) in the order (0,0), (0,1), (1,0), (1,1).
struct Neighbourhood {
    simd::f32x4 near0[3], near1[3], before[3], after[3];
};

// The rows of 4 samples from (x - 1, y + dy, z + dz), less the first corner.
template <class S>
struct SampleRows {
    const S* start;  // sample (x - 1, y, z)
    ptrdiff_t X, XY;
    int first;
    [[gnu::always_inline]] simd::f32x4 operator()(ptrdiff_t dy, ptrdiff_t dz) const {
        return fourLessFirst(start + X * dy + XY * dz, first);
    }
};

// Neighbourhood of a small-integer volume from 12 row loads of 4 samples (x - 1 .. x + 2) instead
// of 32 single loads: each 4 x 4 block of rows transposed gives the columns x - 1 .. x + 2.
template <class S>
[[gnu::always_inline]] inline void loadNeighbourhoodRows(const S* base, ptrdiff_t X, ptrdiff_t XY, Neighbourhood& n) {
    using simd::f32x4;
    const SampleRows<S> row{base - 1, X, XY, int(base[0])};
    // Rows (y + j, z + k), j, k in {0, 1}: columns x - 1, x, x + 1, x + 2.
    f32x4 xb = row(0, 0), lo = row(0, 1), hi = row(1, 0), xa = row(1, 1);
    simd::transpose(xb, lo, hi, xa);
    // Rows y - 1 and y + 2 at z and z + 1; rows z - 1 and z + 2 at y and y + 1.
    f32x4 y0 = row(-1, 0), y1 = row(-1, 1), y2 = row(2, 0), y3 = row(2, 1);
    simd::transpose(y0, y1, y2, y3);  // y1: column x, y2: column x + 1; lanes before, before, after, after
    f32x4 z0 = row(0, -1), z1 = row(1, -1), z2 = row(0, 2), z3 = row(1, 2);
    simd::transpose(z0, z1, z2, z3);
    n.near0[0] = lo, n.near1[0] = hi, n.before[0] = xb, n.after[0] = xa;
    n.near0[1] = simd::shuffle<0, 1, 0, 1>(lo, hi), n.near1[1] = simd::shuffle<2, 3, 2, 3>(lo, hi);
    n.before[1] = simd::shuffle<0, 1, 0, 1>(y1, y2), n.after[1] = simd::shuffle<2, 3, 2, 3>(y1, y2);
    n.near0[2] = simd::shuffle<0, 2, 0, 2>(lo, hi), n.near1[2] = simd::shuffle<1, 3, 1, 3>(lo, hi);
    n.before[2] = simd::shuffle<0, 1, 0, 1>(z1, z2), n.after[2] = simd::shuffle<2, 3, 2, 3>(z1, z2);
}

// Neighbourhood of any other sample type, one sample at a time, each less the first corner in
// double (exact for integer-valued samples of any type).
template <class S>
void loadNeighbourhoodSamples(const S* base, ptrdiff_t X, ptrdiff_t XY, Neighbourhood& n) {
    const double first = double(base[0]);
    auto four = [&](const ptrdiff_t (&o)[4][3]) {
        float v[4];
        for (int i = 0; i < 4; ++i) v[i] = float(double(base[o[i][0] + X * o[i][1] + XY * o[i][2]]) - first);
        return simd::f32x4(v[0], v[1], v[2], v[3]);
    };
    // Per axis: the offsets of near0, near1, before, after over (j, k).
    static constexpr ptrdiff_t kOffsets[3][4][4][3] = {
        {{{0, 0, 0}, {0, 0, 1}, {0, 1, 0}, {0, 1, 1}}, {{1, 0, 0}, {1, 0, 1}, {1, 1, 0}, {1, 1, 1}},
         {{-1, 0, 0}, {-1, 0, 1}, {-1, 1, 0}, {-1, 1, 1}}, {{2, 0, 0}, {2, 0, 1}, {2, 1, 0}, {2, 1, 1}}},
        {{{0, 0, 0}, {0, 0, 1}, {1, 0, 0}, {1, 0, 1}}, {{0, 1, 0}, {0, 1, 1}, {1, 1, 0}, {1, 1, 1}},
         {{0, -1, 0}, {0, -1, 1}, {1, -1, 0}, {1, -1, 1}}, {{0, 2, 0}, {0, 2, 1}, {1, 2, 0}, {1, 2, 1}}},
        {{{0, 0, 0}, {0, 1, 0}, {1, 0, 0}, {1, 1, 0}}, {{0, 0, 1}, {0, 1, 1}, {1, 0, 1}, {1, 1, 1}},
         {{0, 0, -1}, {0, 1, -1}, {1, 0, -1}, {1, 1, -1}}, {{0, 0, 2}, {0, 1, 2}, {1, 0, 2}, {1, 1, 2}}},
    };
    for (int a = 0; a < 3; ++a) {
        n.near0[a] = four(kOffsets[a][0]), n.near1[a] = four(kOffsets[a][1]);
        n.before[a] = four(kOffsets[a][2]), n.after[a] = four(kOffsets[a][3]);
    }
}

// Per axis a the two differences the central-difference weighting takes at each (j, k) of the other
// two coordinates: lo = s(1,j,k) - s(-1,j,k) and hi = s(2,j,k) - s(0,j,k), in Neighbourhood's lane order.
struct CentralDifferences {
    simd::f32x4 lo[3], hi[3];
};

// The differences of n, each the float subtraction of its two loaded samples.
[[gnu::always_inline]] inline CentralDifferences differencesOf(const Neighbourhood& n) {
    CentralDifferences d;
    for (int a = 0; a < 3; ++a) d.lo[a] = n.near1[a] - n.before[a], d.hi[a] = n.after[a] - n.near0[a];
    return d;
}

#if ISOPLANE_SIMD_SSE41
// differencesU8 of the cell's 12 rows of 4 samples (x - 1 .. x + 2) loaded into three vectors of
// four rows: own, the cell's own rows (dy, dz) = (0,0), (0,1), (1,0), (1,1); ys, those before and
// after it in y, (-1,0), (-1,1), (2,0), (2,1); zs, in z, (0,-1), (1,-1), (0,2), (1,2).
[[gnu::always_inline]] inline void differencesOfRows(__m128i own, __m128i ys, __m128i zs, __m128i diff[3]) {
    // Byte 4 r + c holds column x - 1 + c of row r; -1 makes a zero byte (the high byte of each
    // 16-bit lane).
    const __m128i near1_after = _mm_setr_epi8(2, -1, 6, -1, 10, -1, 14, -1, 3, -1, 7, -1, 11, -1, 15, -1);
    const __m128i before_near0 = _mm_setr_epi8(0, -1, 4, -1, 8, -1, 12, -1, 1, -1, 5, -1, 9, -1, 13, -1);
    // y and z: the own rows give near1 and near0, the outer rows before and after; near1 - before
    // in the low lanes and near0 - after, negated, in the high ones.
    const __m128i y_near = _mm_setr_epi8(9, -1, 13, -1, 10, -1, 14, -1, 1, -1, 5, -1, 2, -1, 6, -1);
    const __m128i z_near = _mm_setr_epi8(5, -1, 13, -1, 6, -1, 14, -1, 1, -1, 9, -1, 2, -1, 10, -1);
    const __m128i outer = _mm_setr_epi8(1, -1, 5, -1, 2, -1, 6, -1, 9, -1, 13, -1, 10, -1, 14, -1);
    const __m128i flip_high = _mm_setr_epi16(1, 1, 1, 1, -1, -1, -1, -1);
    diff[0] = _mm_sub_epi16(_mm_shuffle_epi8(own, near1_after), _mm_shuffle_epi8(own, before_near0));
    diff[1] = _mm_sign_epi16(_mm_sub_epi16(_mm_shuffle_epi8(own, y_near), _mm_shuffle_epi8(ys, outer)), flip_high);
    diff[2] = _mm_sign_epi16(_mm_sub_epi16(_mm_shuffle_epi8(own, z_near), _mm_shuffle_epi8(zs, outer)), flip_high);
}

// The differences of the uint8 cell at base (interior) as three vectors of 16-bit lanes, one an
// axis: its 4 lo differences in lanes 0-3, its 4 hi ones in lanes 4-7. A byte shuffle per axis
// picks each lane's samples of the rows, widened to 16 bits, so one 16-bit subtraction gives the
// axis's 4 lo and 4 hi differences.
[[gnu::always_inline]] inline void differencesU8(const uint8_t* base, ptrdiff_t X, ptrdiff_t XY, __m128i diff[3]) {
    const uint8_t* start = base - 1;
    auto row = [&](ptrdiff_t dy, ptrdiff_t dz) {
        int32_t bytes;
        std::memcpy(&bytes, start + X * dy + XY * dz, 4);
        return bytes;
    };
    // The rows in the lane order of each axis's other two coordinates.
    differencesOfRows(_mm_setr_epi32(row(0, 0), row(0, 1), row(1, 0), row(1, 1)),
                      _mm_setr_epi32(row(-1, 0), row(-1, 1), row(2, 0), row(2, 1)),
                      _mm_setr_epi32(row(0, -1), row(1, -1), row(0, 2), row(1, 2)), diff);
}

// differencesU8 as floats, each converted once. The float subtraction of two samples less the first
// corner gives the same float: both operands and the difference are integers below 2^9 in
// magnitude, so every step is exact, and an equal pair gives +0 either way.
[[gnu::always_inline]] inline CentralDifferences loadDifferencesU8(const uint8_t* base, ptrdiff_t X, ptrdiff_t XY) {
    __m128i diff[3];
    differencesU8(base, X, XY, diff);
    CentralDifferences d;
    for (int a = 0; a < 3; ++a) {
        d.lo[a] = _mm_cvtepi32_ps(_mm_cvtepi16_epi32(diff[a]));
        d.hi[a] = _mm_cvtepi32_ps(_mm_cvtepi16_epi32(_mm_unpackhi_epi64(diff[a], diff[a])));
    }
    return d;
}
#endif

// Per axis a the corners' central differences weighted by their trilinear weights:
//   g_a = 1/2 Σ_{j,k} w_j w_k [(1 - p_a)(s(1,j,k) - s(-1,j,k)) + p_a (s(2,j,k) - s(0,j,k))]
// over the other two coordinates (j, k), the four (j, k) terms in one vector. Every load feeds it
// the same floats, so every sample type and both backends give the same bits for the same values.
// at: p_0, p_1, p_2 in lanes 0..2 (lane 3 is not read); returns g_0, g_1, g_2 in lanes 0..2 and 0
// in lane 3, so that a caller keeps the gradient in a register.
[[gnu::always_inline]] inline simd::f32x4 combineDifferences(const CentralDifferences& dif, simd::f32x4 at) {
#if ISOPLANE_SIMD_SSE41
    // The same products and sums from fewer shuffles: the weights' lanes picked from one vector
    // of 1 - p_k and one of p_k, and each axis's ((t0 + t1) + (t2 + t3)) as two horizontal adds,
    // which add the same pairs in the same order as the transposed sum below.
    const __m128 rest = _mm_sub_ps(_mm_set1_ps(1.0f), at.v);
    const __m128 w0 = _mm_shuffle_ps(rest, at.v, _MM_SHUFFLE(0, 0, 0, 0));
    const __m128 w1 = _mm_shuffle_ps(rest, at.v, _MM_SHUFFLE(1, 1, 1, 1));
    const __m128 w2 = _mm_shuffle_ps(rest, at.v, _MM_SHUFFLE(2, 2, 2, 2));
    const __m128 u1 = _mm_shuffle_ps(w1, w1, _MM_SHUFFLE(2, 0, 2, 0)), u2 = _mm_shuffle_ps(w2, w2, _MM_SHUFFLE(2, 0, 2, 0));
    const __m128 weight[3] = {_mm_mul_ps(w1, u2), _mm_mul_ps(w0, u2), _mm_mul_ps(w0, u1)};
    const __m128 rest_of[3] = {_mm_shuffle_ps(rest, rest, 0x00), _mm_shuffle_ps(rest, rest, 0x55),
                               _mm_shuffle_ps(rest, rest, 0xaa)};
    const __m128 at_of[3] = {_mm_shuffle_ps(at.v, at.v, 0x00), _mm_shuffle_ps(at.v, at.v, 0x55),
                             _mm_shuffle_ps(at.v, at.v, 0xaa)};
    __m128 t[3];
    for (int a = 0; a < 3; ++a)
        t[a] = _mm_mul_ps(weight[a], _mm_add_ps(_mm_mul_ps(rest_of[a], dif.lo[a].v), _mm_mul_ps(at_of[a], dif.hi[a].v)));
    return _mm_mul_ps(_mm_set1_ps(0.5f), _mm_hadd_ps(_mm_hadd_ps(t[0], t[1]), _mm_hadd_ps(t[2], _mm_setzero_ps())));
#else
    using simd::f32x4;
    const float p[3] = {at.lane<0>(), at.lane<1>(), at.lane<2>()};
    const f32x4 w0(1 - p[0], 1 - p[0], p[0], p[0]), w1(1 - p[1], 1 - p[1], p[1], p[1]);
    const f32x4 u1(1 - p[1], p[1], 1 - p[1], p[1]), u2(1 - p[2], p[2], 1 - p[2], p[2]);
    const f32x4 weight[3] = {w1 * u2, w0 * u2, w0 * u1};
    f32x4 t[4];
    for (int a = 0; a < 3; ++a) {
        const f32x4 d = f32x4::splat(1 - p[a]) * dif.lo[a] + f32x4::splat(p[a]) * dif.hi[a];
        t[a] = weight[a] * d;
    }
    t[3] = f32x4::zero();
    simd::transpose(t[0], t[1], t[2], t[3]);
    return f32x4::splat(0.5f) * ((t[0] + t[1]) + (t[2] + t[3]));
#endif
}

// combineDifferences of the neighbourhood n at p, into g.
[[gnu::always_inline]] inline void combineNeighbourhood(const Neighbourhood& n, const float p[3], float g[3]) {
    alignas(16) float out[4];
    combineDifferences(differencesOf(n), simd::f32x4(p[0], p[1], p[2], 0.0f)).store(out);
    g[0] = out[0], g[1] = out[1], g[2] = out[2];
}

// One-sided differences on the volume's border, in double. Per axis and corner coordinate the
// offsets of the samples after and before and the difference's scale are set once, not per
// corner: the same products and sums in the same order, and x * 0.5 is x / 2 exactly.
template <class S>
void centralDifferenceOnBorder(const S* data, const std::array<size_t, 3>& dims, size_t x, size_t y, size_t z,
                               const float p[3], float g[3]) {
    const size_t X = dims[0], XY = dims[0] * dims[1];
    const size_t cell[3] = {x, y, z};
    const ptrdiff_t stride[3] = {1, ptrdiff_t(X), ptrdiff_t(XY)};
    const float w[3][2] = {{1 - p[0], p[0]}, {1 - p[1], p[1]}, {1 - p[2], p[2]}};
    ptrdiff_t after[3][2], before[3][2];
    double scale[3][2];
    for (int a = 0; a < 3; ++a)
        for (int b = 0; b < 2; ++b) {
            const bool first = cell[a] + size_t(b) == 0, last = cell[a] + size_t(b) + 1 == dims[a];
            after[a][b] = last ? 0 : stride[a], before[a][b] = first ? 0 : -stride[a];
            scale[a][b] = first || last ? 1.0 : 0.5;
        }
    const S* const base = data + x + X * y + XY * z;
    double sum[3] = {0, 0, 0};
    for (int i = 0; i < 8; ++i) {
        const int b[3] = {(i >> 2) & 1, (i >> 1) & 1, i & 1};
        const S* const s = base + b[0] + stride[1] * b[1] + stride[2] * b[2];
        const double weight = double(w[0][b[0]]) * w[1][b[1]] * w[2][b[2]];
        for (int a = 0; a < 3; ++a) {
            const double hi = double(s[after[a][b[a]]]), lo = double(s[before[a][b[a]]]);
            sum[a] += weight * (hi - lo) * scale[a][b[a]];
        }
    }
    for (int a = 0; a < 3; ++a) g[a] = float(sum[a]);
}

}  // namespace central_detail

// g: the gradient per index unit at p (cell coordinates in [0, 1]^3) of the cell whose lowest
// corner is sample (x, y, z) of a volume of dims samples (each at least 2; x <= dims[0] - 2, ...).
// Away from the border every difference is central: the 8 corners and the 24 samples one step
// outside the cell along each axis, relative to the first corner (differences only; exact in
// float for integer-valued samples of any type, so that the same values give the same normal
// whether stored as uint8, int16, float32 or float64).
// at: p in lanes 0..2 (lane 3 is not read); returns g in lanes 0..2, 0 in lane 3.
template <class S>
[[gnu::always_inline]] inline simd::f32x4 centralDifferenceVector(const S* data, const std::array<size_t, 3>& dims,
                                                                  size_t x, size_t y, size_t z, simd::f32x4 at) {
    // 1 <= x and x + 2 < dims[0] as one unsigned compare (x - 1 wraps below 1; dims[0] >= 2).
    if (!(x - 1 < dims[0] - 3 && y - 1 < dims[1] - 3 && z - 1 < dims[2] - 3)) {
        const float p[3] = {at.lane<0>(), at.lane<1>(), at.lane<2>()};
        float g[3];
        central_detail::centralDifferenceOnBorder(data, dims, x, y, z, p, g);
        return simd::f32x4(g[0], g[1], g[2], 0.0f);
    }
    const ptrdiff_t X = ptrdiff_t(dims[0]), XY = ptrdiff_t(dims[0] * dims[1]);
    const S* base = data + x + size_t(X) * y + size_t(XY) * z;
#if ISOPLANE_SIMD_SSE41
    if constexpr (std::is_same_v<S, uint8_t>)
        return central_detail::combineDifferences(central_detail::loadDifferencesU8(base, X, XY), at);
#endif
    central_detail::Neighbourhood n;
    if constexpr (central_detail::kSmallInteger<S>) central_detail::loadNeighbourhoodRows(base, X, XY, n);
    else central_detail::loadNeighbourhoodSamples(base, X, XY, n);
    return central_detail::combineDifferences(central_detail::differencesOf(n), at);
}

// centralDifferenceVector at p, into g.
template <class S>
[[gnu::always_inline]] inline void centralDifferenceAt(const S* data, const std::array<size_t, 3>& dims, size_t x,
                                                       size_t y, size_t z, const float p[3], float g[3]) {
    alignas(16) float out[4];
    centralDifferenceVector(data, dims, x, y, z, simd::f32x4(p[0], p[1], p[2], 0.0f)).store(out);
    g[0] = out[0], g[1] = out[1], g[2] = out[2];
}

ISOPLANE_SIMD_KERNELS_END
}  // namespace isoplane

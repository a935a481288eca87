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

// Per axis a the corners' central differences weighted by their trilinear weights:
//   g_a = 1/2 Σ_{j,k} w_j w_k [(1 - p_a)(s(1,j,k) - s(-1,j,k)) + p_a (s(2,j,k) - s(0,j,k))]
// over the other two coordinates (j, k), the four (j, k) terms in one vector. Both loads feed it
// the same floats, so every sample type and both backends give the same bits for the same values.
[[gnu::always_inline]] inline void combineNeighbourhood(const Neighbourhood& n, const float p[3], float g[3]) {
    using simd::f32x4;
    const f32x4 w0(1 - p[0], 1 - p[0], p[0], p[0]), w1(1 - p[1], 1 - p[1], p[1], p[1]);
    const f32x4 u1(1 - p[1], p[1], 1 - p[1], p[1]), u2(1 - p[2], p[2], 1 - p[2], p[2]);
    const f32x4 weight[3] = {w1 * u2, w0 * u2, w0 * u1};
    f32x4 t[4];
    for (int a = 0; a < 3; ++a) {
        const f32x4 d =
            f32x4::splat(1 - p[a]) * (n.near1[a] - n.before[a]) + f32x4::splat(p[a]) * (n.after[a] - n.near0[a]);
        t[a] = weight[a] * d;
    }
    t[3] = f32x4::zero();
    simd::transpose(t[0], t[1], t[2], t[3]);
    const f32x4 sum = f32x4::splat(0.5f) * ((t[0] + t[1]) + (t[2] + t[3]));
    float out[4];
    sum.store(out);
    g[0] = out[0], g[1] = out[1], g[2] = out[2];
}

// One-sided differences on the volume's border, in double.
template <class S>
void centralDifferenceOnBorder(const S* data, const std::array<size_t, 3>& dims, size_t x, size_t y, size_t z,
                               const float p[3], float g[3]) {
    const size_t X = dims[0], XY = dims[0] * dims[1];
    const size_t stride[3] = {1, X, XY};
    const float w[3][2] = {{1 - p[0], p[0]}, {1 - p[1], p[1]}, {1 - p[2], p[2]}};
    double sum[3] = {0, 0, 0};
    for (int i = 0; i < 8; ++i) {
        const size_t c[3] = {x + ((i >> 2) & 1), y + ((i >> 1) & 1), z + (i & 1)};
        const size_t at = c[0] + X * c[1] + XY * c[2];
        const double weight = double(w[0][(i >> 2) & 1]) * w[1][(i >> 1) & 1] * w[2][i & 1];
        for (int a = 0; a < 3; ++a) {
            const bool first = c[a] == 0, last = c[a] + 1 == dims[a];
            const double hi = double(data[last ? at : at + stride[a]]), lo = double(data[first ? at : at - stride[a]]);
            sum[a] += weight * (hi - lo) / (first || last ? 1.0 : 2.0);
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
template <class S>
[[gnu::always_inline]] inline void centralDifferenceAt(const S* data, const std::array<size_t, 3>& dims, size_t x,
                                                       size_t y, size_t z, const float p[3], float g[3]) {
    if (!(x >= 1 && x + 2 < dims[0] && y >= 1 && y + 2 < dims[1] && z >= 1 && z + 2 < dims[2])) {
        central_detail::centralDifferenceOnBorder(data, dims, x, y, z, p, g);
        return;
    }
    const ptrdiff_t X = ptrdiff_t(dims[0]), XY = ptrdiff_t(dims[0] * dims[1]);
    const S* base = data + x + size_t(X) * y + size_t(XY) * z;
    central_detail::Neighbourhood n;
    if constexpr (central_detail::kSmallInteger<S>) central_detail::loadNeighbourhoodRows(base, X, XY, n);
    else central_detail::loadNeighbourhoodSamples(base, X, XY, n);
    central_detail::combineNeighbourhood(n, p, g);
}

ISOPLANE_SIMD_KERNELS_END
}  // namespace isoplane

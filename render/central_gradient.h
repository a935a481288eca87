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
#include <type_traits>

#include "common/simd.h"

namespace isoplane {
ISOPLANE_SIMD_KERNELS_BEGIN

// g: the gradient per index unit at p (cell coordinates in [0, 1]^3) of the cell whose lowest
// corner is sample (x, y, z) of a volume of dims samples (each at least 2; x <= dims[0] - 2, ...).
template <class S>
void centralDifferenceAt(const S* data, const std::array<size_t, 3>& dims, size_t x, size_t y, size_t z,
                         const float p[3], float g[3]) {
    const size_t X = dims[0], XY = dims[0] * dims[1];
    if (x >= 1 && x + 2 < dims[0] && y >= 1 && y + 2 < dims[1] && z >= 1 && z + 2 < dims[2]) {
        // Away from the border every difference is central. The 8 corners and the 24 samples one
        // step outside the cell along each axis are loaded once, relative to the first corner
        // (differences only; exact in float for integer-valued samples of any type, so that the
        // same values give the same normal whether stored as uint8, int16, float32 or float64),
        // and per axis a the corners' differences are weighted by their trilinear weights:
        //   g_a = 1/2 Σ_{j,k} w_j w_k [(1 - p_a)(s(1,j,k) - s(-1,j,k)) + p_a (s(2,j,k) - s(0,j,k))]
        // over the other two coordinates (j, k), the four (j, k) terms in one vector.
        const S* base = data + x + X * y + XY * z;
        const S first = base[0];
        auto rel = [first](S value) {
            if constexpr (std::is_integral_v<S> && sizeof(S) <= 2) return float(int(value) - int(first));
            else return float(double(value) - double(first));
        };
        auto sample = [&](ptrdiff_t dx, ptrdiff_t dy, ptrdiff_t dz) { return base[dx + ptrdiff_t(X) * dy + ptrdiff_t(XY) * dz]; };
        using O = std::array<ptrdiff_t, 3>;
        // Four samples as one float vector: small integers widened and subtracted in integer
        // lanes (one conversion for four), other types one at a time.
        using simd::f32x4;
        auto four = [&](O a, O b, O c, O d) {
            if constexpr (std::is_integral_v<S> && sizeof(S) <= 2) {
                const simd::i32x4 v(int(sample(a[0], a[1], a[2])), int(sample(b[0], b[1], b[2])),
                                    int(sample(c[0], c[1], c[2])), int(sample(d[0], d[1], d[2])));
                return simd::toFloat(v - simd::i32x4::splat(int(first)));
            } else {
                return f32x4(rel(sample(a[0], a[1], a[2])), rel(sample(b[0], b[1], b[2])), rel(sample(c[0], c[1], c[2])),
                             rel(sample(d[0], d[1], d[2])));
            }
        };
        // Corners i = 4x + 2y + z: lo holds x = 0, hi x = 1.
        const f32x4 lo = four(O{0, 0, 0}, O{0, 0, 1}, O{0, 1, 0}, O{0, 1, 1});
        const f32x4 hi = four(O{1, 0, 0}, O{1, 0, 1}, O{1, 1, 0}, O{1, 1, 1});
        // Along x over (y, z) = (0,0), (0,1), (1,0), (1,1); along y over (x, z); along z over (x, y).
        const f32x4 x_before = four(O{-1, 0, 0}, O{-1, 0, 1}, O{-1, 1, 0}, O{-1, 1, 1});
        const f32x4 x_after = four(O{2, 0, 0}, O{2, 0, 1}, O{2, 1, 0}, O{2, 1, 1});
        const f32x4 y_before = four(O{0, -1, 0}, O{0, -1, 1}, O{1, -1, 0}, O{1, -1, 1});
        const f32x4 y_after = four(O{0, 2, 0}, O{0, 2, 1}, O{1, 2, 0}, O{1, 2, 1});
        const f32x4 z_before = four(O{0, 0, -1}, O{0, 1, -1}, O{1, 0, -1}, O{1, 1, -1});
        const f32x4 z_after = four(O{0, 0, 2}, O{0, 1, 2}, O{1, 0, 2}, O{1, 1, 2});
        // The corners at coordinate 0 and 1 of each axis, in the same (j, k) order.
        const f32x4 y0 = simd::shuffle<0, 1, 0, 1>(lo, hi), y1 = simd::shuffle<2, 3, 2, 3>(lo, hi);
        const f32x4 z0 = simd::shuffle<0, 2, 0, 2>(lo, hi), z1 = simd::shuffle<1, 3, 1, 3>(lo, hi);
        const f32x4 w0(1 - p[0], 1 - p[0], p[0], p[0]), w1(1 - p[1], 1 - p[1], p[1], p[1]);
        const f32x4 u1(1 - p[1], p[1], 1 - p[1], p[1]), u2(1 - p[2], p[2], 1 - p[2], p[2]);
        auto term = [](f32x4 near0, f32x4 near1, f32x4 before, f32x4 after, float pa, f32x4 weight) {
            const f32x4 d = f32x4::splat(1 - pa) * (near1 - before) + f32x4::splat(pa) * (after - near0);
            return weight * d;
        };
        f32x4 tx = term(lo, hi, x_before, x_after, p[0], w1 * u2);
        f32x4 ty = term(y0, y1, y_before, y_after, p[1], w0 * u2);
        f32x4 tz = term(z0, z1, z_before, z_after, p[2], w0 * u1);
        f32x4 tw = f32x4::zero();
        simd::transpose(tx, ty, tz, tw);
        const f32x4 sum = f32x4::splat(0.5f) * ((tx + ty) + (tz + tw));
        float out[4];
        sum.store(out);
        g[0] = out[0], g[1] = out[1], g[2] = out[2];
        return;
    }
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

ISOPLANE_SIMD_KERNELS_END
}  // namespace isoplane

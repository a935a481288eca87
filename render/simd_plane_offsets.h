// SPDX-License-Identifier: BSD-3-Clause
// The plane offsets of four cells at once (render/coverage.h's planeOffset), one cell a lane.
// planeOffset itself is vector code within one cell: its five sums each end in a horizontal add,
// and its three divisions and its fallbacks are scalar. Across four cells the sums are vertical
// adds in the same order, the divisions and tests one instruction for all four, and the marks
// of the vertices that end a crossing edge come from the edges' sign changes instead of a table.
// Every lane gives planeOffset's float bit for bit (tests/render/simd_plane_offsets_test.cpp).
#pragma once

#include <cstddef>

#include "common/simd.h"
#include "render/coverage.h"
#include "render/simd_lanes.h"

namespace isoplane {
ISOPLANE_SIMD_KERNELS_BEGIN
namespace plane_offsets_detail {

static_assert(offsetof(FragmentShape, slab_eps) == offsetof(FragmentShape, normal) + 3 * sizeof(float),
              "a shape's normal and one more float: four floats in a row");

// (x0 + x2) + (x1 + x3) with x_i = a_i + a_{i+4}: simd::horizontalSum of a_lo + a_hi, per lane.
inline simd::f32x4 sumAsPlaneOffset(const simd::f32x4 a[8]) {
    return ((a[0] + a[4]) + (a[2] + a[6])) + ((a[1] + a[5]) + (a[3] + a[7]));
}

// Lane c of rows[i] = lane i of the four vectors (i < 4) that in[c] points to, for 8 floats each.
inline void transposeEight(const float* const in[4], simd::f32x4 rows[8]) {
    using simd::f32x4;
    for (int half = 0; half < 2; ++half) {
        f32x4 a = f32x4::load(in[0] + 4 * half), b = f32x4::load(in[1] + 4 * half);
        f32x4 c = f32x4::load(in[2] + 4 * half), d = f32x4::load(in[3] + 4 * half);
        simd::transpose(a, b, c, d);
        rows[4 * half] = a, rows[4 * half + 1] = b, rows[4 * half + 2] = c, rows[4 * half + 3] = d;
    }
}

}  // namespace plane_offsets_detail

// out[c] = planeOffset(*shape[c], value[c], iso[c]) for c < 4, bit for bit: value[c] points to
// a cell's 8 samples (vertex 4x + 2y + z, as CellWork::value).
[[gnu::always_inline]] inline void planeOffsets4(const FragmentShape* const shape[4], const float* const value[4],
                                                 const float iso[4], float out[4]) {
    using simd::f32x4;
    using namespace plane_offsets_detail;
    // The normals, one component a row (the fourth row is each shape's slab_eps, unused).
    f32x4 n0 = f32x4::load(&shape[0]->normal[0]), n1 = f32x4::load(&shape[1]->normal[0]);
    f32x4 n2 = f32x4::load(&shape[2]->normal[0]), unused = f32x4::load(&shape[3]->normal[0]);
    simd::transpose(n0, n1, n2, unused);
    f32x4 v[8];
    transposeEight(value, v);
    const f32x4 iso4 = f32x4::load(iso);
    // n.p_i, as planeOffset forms it: n1 * (0, 0, 1, 1) + n2 * (0, 1, 0, 1), plus n0 for x = 1.
    f32x4 d[8];
    const float y_of[4] = {0, 0, 1, 1}, z_of[4] = {0, 1, 0, 1};
    for (int i = 0; i < 4; ++i) {
        d[i] = n1 * f32x4::splat(y_of[i]) + n2 * f32x4::splat(z_of[i]);
        d[i + 4] = d[i] + n0;
    }
    // Vertex i is marked when an edge from it changes side: above(i) != above(i ^ bit).
    f32x4 above[8], m[8], md[8];
    for (int i = 0; i < 8; ++i) above[i] = simd::greater(v[i], iso4);
    const f32x4 one = f32x4::splat(1.0f);
    for (int i = 0; i < 8; ++i) {
        const f32x4 changes = simd::bitOr(simd::bitOr(simd::bitXor(above[i], above[i ^ 1]), simd::bitXor(above[i], above[i ^ 2])),
                                          simd::bitXor(above[i], above[i ^ 4]));
        m[i] = changes & one;
        md[i] = m[i] * d[i];
    }
    f32x4 dd[8], mv[8], mdv[8];
    for (int i = 0; i < 8; ++i) dd[i] = md[i] * d[i], mv[i] = m[i] * v[i], mdv[i] = md[i] * v[i];
    const f32x4 w = sumAsPlaneOffset(m), sd = sumAsPlaneOffset(md), sdd = sumAsPlaneOffset(dd);
    const f32x4 sv = sumAsPlaneOffset(mv), sdv = sumAsPlaneOffset(mdv);
    const f32x4 det = w * sdd - sd * sd;
    const f32x4 fitted = simd::greater(det, f32x4::splat(1e-6f) * w * w);
    const f32x4 slope = simd::divide(w * sdv - sd * sv, det);
    const f32x4 rho = simd::divide(iso4 - simd::divide(sv - slope * sd, w), slope);
    const f32x4 valid = fitted & simd::notEqual(slope, f32x4::zero()) & simd::finiteLanes(rho);
    // The tuples' offsets, and std::clamp(rho, tuple - shift, tuple + shift).
    const f32x4 tuple(shape[0]->rho, shape[1]->rho, shape[2]->rho, shape[3]->rho);
    const f32x4 shift = f32x4::splat(float(kPlaneShift));
    const f32x4 lo = tuple - shift, hi = tuple + shift;
    const f32x4 clamped = simd::select(simd::greater(lo, rho), lo, simd::select(simd::greater(rho, hi), hi, rho));
    simd::select(valid, clamped, tuple).store(out);
}

ISOPLANE_SIMD_KERNELS_END
}  // namespace isoplane

// SPDX-License-Identifier: BSD-3-Clause
// The slab test of render/coverage.h over a fragment's footprint, as an inline kernel that hands
// each pixel's 4 x 4 sub-sample mask to the caller as it is made: the compositing loop unites it
// with the pixel's mask at once, and pixels outside the image or the band are not tested at all.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>

#include "render/coverage.h"
#include "common/simd.h"
#include "render/simd_lanes.h"

namespace isoplane {
ISOPLANE_SIMD_KERNELS_BEGIN
namespace fragment_masks_detail {

// The slab test on biased values. A sub-sample is inside when each of its three slab values lies
// in 0 ..= width read as unsigned, that is when their unsigned maximum does. Biased by 2^15
// (v + 0x8000 modulo 2^16), unsigned order becomes signed order, so the lanes outside are those
// whose signed maximum of the three biased values exceeds width - 2^15 (outside_above): two
// maxima and one compare a register, with no copy kept for the compare.
inline simd::i16x8 outsideSlabs(simd::i16x8 x, simd::i16x8 y, simd::i16x8 z, simd::i16x8 outside_above) {
    return simd::greaterSigned(simd::maxSigned(simd::maxSigned(x, y), z), outside_above);
}

// The 16-bit coefficients of a shape as two loads: [g0 g1 g2 h0 h1 h2 . .] (per pixel) and
// [g8_0 g8_1 g8_2 h8_0 h8_1 h8_2 width .] (per eighth of a pixel, and the slab width).
static_assert(offsetof(FragmentShape, bbox) + 16 <= sizeof(FragmentShape) &&
                  offsetof(FragmentShape, slab_h) == offsetof(FragmentShape, slab_g) + 6 &&
                  offsetof(FragmentShape, slab_h8) == offsetof(FragmentShape, slab_g8) + 6 &&
                  offsetof(FragmentShape, slab_width) == offsetof(FragmentShape, slab_g8) + 12 &&
                  offsetof(FragmentShape, slab_g8) + 16 <= sizeof(FragmentShape),
              "the shape's slab coefficients in the order the kernel loads them");

// Slab k's lane vectors: its sub-samples' biased values at the rectangle's first pixel (rows 0-1
// in lo, 2-3 in hi: sub-sample (i, j) at ((2i + 1) / 8, (2j + 1) / 8) of the pixel, lane i + 4 j)
// and its steps per pixel column and row.
template <int k>
[[gnu::always_inline]] inline void slabLanes(simd::i16x8 start, simd::i16x8 per_pixel, simd::i16x8 per_eighth,
                                             simd::i16x8& lo, simd::i16x8& hi, simd::i16x8& dcol, simd::i16x8& drow) {
    using simd::broadcastLane;
    using simd::i16x8;
    const i16x8 odd_i(1, 3, 5, 7, 1, 3, 5, 7), odd_j0(1, 1, 1, 1, 3, 3, 3, 3);
    const i16x8 down = broadcastLane<k + 3>(per_eighth);
    lo = broadcastLane<k>(start) + broadcastLane<k>(per_eighth) * odd_i + down * odd_j0;
    hi = lo + down * i16x8::splat(4);  // rows 2-3: odd_j0 + 4
    dcol = broadcastLane<k>(per_pixel);
    drow = broadcastLane<k + 3>(per_pixel);
}

}  // namespace fragment_masks_detail

// Where a fragment's slab test starts, as both kernels of the masks (this one and
// render/fragment_masks_avx2.h) take it: the pixels visited (first and last column and row), and
// the three slabs' biased values (outsideSlabs) at the first pixel visited, lanes 0-2.
struct FragmentStart {
    simd::i16x8 start;
    int first_col, last_col, first_row, last_row;
};

// The view's constants of the slab test in single precision, as the test converts them. A
// block's cells may take them once: the pixel stores in between may alias the view's fields,
// which the test would otherwise load and convert again for every cell.
struct FragmentViewConstants {
    explicit FragmentViewConstants(const CoverageView& view)
        : vertex0_u(float(view.vertex0[0])), vertex0_v(float(view.vertex0[1])),
          e(float(view.e[0]), float(view.e[1]), float(view.e[2]), 0.0f), fixed_scale(float(view.fixed_scale)) {}
    float vertex0_u, vertex0_v;
    simd::f32x4 e;
    float fixed_scale;
};

// The start of forFragmentMasks' test (its arguments, the view's constants in vc); writes rect
// and returns false when no pixel is visited.
[[gnu::always_inline]] inline bool fragmentStart(const FragmentViewConstants& vc, const FragmentShape& s, float rho,
                                                 int K, float fu, float fv, const int clip[4], int rect[4],
                                                 FragmentStart& out) {
    using simd::f32x4;
    using simd::i16x8;
    using simd::i32x4;
    const float ou = vc.vertex0_u + fu, ov = vc.vertex0_v + fv;
    // The box's pixels, one lane each (first column, last column, first row, last row):
    // floor(bbox / 256 + marker offset), within the footprint, then within clip.
    const unsigned char* const bytes = reinterpret_cast<const unsigned char*>(&s);
    const f32x4 box_units = simd::lowLanesToFloat(simd::loadI16x8(bytes + offsetof(FragmentShape, bbox)));
    const i32x4 box_floor = simd::floorToInt32(box_units * f32x4::splat(1.0f / 256.0f) + f32x4(ou, ou, ov, ov));
    const i32x4 box = simd::min(simd::maxSigned(box_floor, i32x4(0, INT32_MIN, 0, INT32_MIN)),
                                i32x4(INT32_MAX, K - 1, INT32_MAX, K - 1));
    simd::storeI32x4(box, rect);
    i32x4 visited = box;
    if (clip) {
        const i32x4 clip_v = simd::loadI32x4(clip);
        visited = simd::min(simd::maxSigned(box, simd::evenOddLanes(clip_v, i32x4::splat(INT32_MIN))),
                            simd::evenOddLanes(i32x4::splat(INT32_MAX), clip_v));
    }
    const int c0 = box.lane<0>(), r0 = box.lane<2>();
    out.first_col = visited.lane<0>(), out.last_col = visited.lane<1>();
    out.first_row = visited.lane<2>(), out.last_row = visited.lane<3>();
    if (out.first_col > out.last_col || out.first_row > out.last_row) return false;
    // The three slabs' bases at the box's first pixel, one float lane each:
    // (e_k rho + eps) Q + g_k (c0 - ou) + h_k (r0 - ov), rounded to the nearest fixed-point unit.
    const i16x8 per_pixel = simd::loadI16x8(bytes + offsetof(FragmentShape, slab_g));
    const i16x8 per_row = simd::shiftLanesDown<3>(per_pixel);
    const f32x4 base = (vc.e * f32x4::splat(rho) + f32x4::splat(s.slab_eps)) * f32x4::splat(vc.fixed_scale) +
                       simd::lowLanesToFloat(per_pixel) * f32x4::splat(float(c0) - ou) +
                       simd::lowLanesToFloat(per_row) * f32x4::splat(float(r0) - ov);
    // Biased by 2^15 (outsideSlabs), then stepped to the first pixel visited: without a clip that
    // is the box's first pixel, and a step of zero pixels would add zero.
    out.start = simd::roundToInt16Low(base) + i16x8::splat(int16_t(-32768));
    if (clip)
        out.start = out.start + per_pixel * i16x8::splat(int16_t(out.first_col - c0)) +
                    per_row * i16x8::splat(int16_t(out.first_row - r0));
    return true;
}

// Calls visit(row, col, mask) with the 4 x 4 sub-sample mask (bit 4 j + i: column i, row j of the
// pixel's sub-samples) that the fragment n.x = rho covers in pixel (col, row) of a K x K footprint
// whose first pixel is at screen offset -(vertex0 + f) from the cell's vertex 0, f = (fu, fv) the
// marker's sub-pixel position in [0, 1)^2. Row by row, for the pixels of rect = {first column,
// last column, first row, last row} (written: the shape's bounding box within the footprint, empty
// when first > last) that also lie in clip (the same form, footprint coordinates; nullptr: the
// whole footprint lies in the image and the band, so nothing is clipped). The slab values
// of a pixel are those of the rectangle's first pixel stepped by whole pixels in 16-bit wrapping
// arithmetic, so clipping does not change any mask. Always inlined: the visitor's state stays in
// registers, not behind the closure's references.
template <class Visit>
[[gnu::always_inline]] inline void forFragmentMasks(const CoverageView& view, const FragmentShape& s, float rho, int K,
                                                    float fu, float fv, const int clip[4], int rect[4], Visit&& visit) {
    using fragment_masks_detail::outsideSlabs;
    using fragment_masks_detail::slabLanes;
    using simd::i16x8;
    FragmentStart at;
    if (!fragmentStart(FragmentViewConstants(view), s, rho, K, fu, fv, clip, rect, at)) return;
    const unsigned char* const bytes = reinterpret_cast<const unsigned char*>(&s);
    const i16x8 per_pixel = simd::loadI16x8(bytes + offsetof(FragmentShape, slab_g));
    const i16x8 per_eighth = simd::loadI16x8(bytes + offsetof(FragmentShape, slab_g8));
    i16x8 lo[3], hi[3], dcol[3], drow[3];
    slabLanes<0>(at.start, per_pixel, per_eighth, lo[0], hi[0], dcol[0], drow[0]);
    slabLanes<1>(at.start, per_pixel, per_eighth, lo[1], hi[1], dcol[1], drow[1]);
    slabLanes<2>(at.start, per_pixel, per_eighth, lo[2], hi[2], dcol[2], drow[2]);
    const i16x8 outside_above = simd::broadcastLane<6>(per_eighth) + i16x8::splat(int16_t(-32768));
    for (int row = at.first_row; row <= at.last_row; ++row) {
        i16x8 x0 = lo[0], x1 = hi[0], y0 = lo[1], y1 = hi[1], z0 = lo[2], z1 = hi[2];
        for (int col = at.first_col; col <= at.last_col; ++col) {
            const uint32_t outside = simd::signMask(outsideSlabs(x0, y0, z0, outside_above), outsideSlabs(x1, y1, z1, outside_above));
            visit(row, col, outside ^ kCoverageFull);
            x0 = x0 + dcol[0], x1 = x1 + dcol[0];
            y0 = y0 + dcol[1], y1 = y1 + dcol[1];
            z0 = z0 + dcol[2], z1 = z1 + dcol[2];
        }
        for (int k = 0; k < 3; ++k) lo[k] = lo[k] + drow[k], hi[k] = hi[k] + drow[k];
    }
}

ISOPLANE_SIMD_KERNELS_END
}  // namespace isoplane

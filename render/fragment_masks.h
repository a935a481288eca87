// SPDX-License-Identifier: BSD-3-Clause
// The slab test of render/coverage.h over a fragment's footprint, as an inline kernel that hands
// each pixel's 4 x 4 sub-sample mask to the caller as it is made: the compositing loop unites it
// with the pixel's mask at once, and pixels outside the image or the band are not tested at all.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdint>

#include "render/coverage.h"
#include "common/simd.h"

namespace isoplane {
ISOPLANE_SIMD_KERNELS_BEGIN
namespace fragment_masks_detail {

// Lanes whose three 16-bit slab values all lie in 0 ..= width, as all-ones lanes. Read as
// unsigned, a negative value wraps above any width, so the three tests are one on their unsigned
// maximum: four instructions a register instead of eight.
inline simd::i16x8 inSlabs(simd::i16x8 x, simd::i16x8 y, simd::i16x8 z, simd::i16x8 width) {
    const simd::i16x8 v = simd::maxUnsigned(simd::maxUnsigned(x, y), z);
    return simd::equal(simd::minUnsigned(v, width), v);
}

}  // namespace fragment_masks_detail

// Calls visit(row, col, mask) with the 4 x 4 sub-sample mask (bit 4 j + i: column i, row j of the
// pixel's sub-samples) that the fragment n.x = rho covers in pixel (col, row) of a K x K footprint
// whose first pixel is at screen offset -(vertex0 + f) from the cell's vertex 0, f = (fu, fv) the
// marker's sub-pixel position in [0, 1)^2. Row by row, for the pixels of rect = {first column,
// last column, first row, last row} (written: the shape's bounding box within the footprint, empty
// when first > last) that also lie in clip (the same form, footprint coordinates). The slab values
// of a pixel are those of the rectangle's first pixel stepped by whole pixels in 16-bit wrapping
// arithmetic, so clipping does not change any mask.
template <class Visit>
inline void forFragmentMasks(const CoverageView& view, const FragmentShape& s, float rho, int K, float fu, float fv,
                             const int clip[4], int rect[4], Visit&& visit) {
    using fragment_masks_detail::inSlabs;
    const float ou = float(view.vertex0[0]) + fu, ov = float(view.vertex0[1]) + fv;
    const float unit = 1.0f / 256.0f;
    const int c0 = std::max(0, int(std::floor(s.bbox[0] * unit + ou))), c1 = std::min(K - 1, int(std::floor(s.bbox[1] * unit + ou)));
    const int r0 = std::max(0, int(std::floor(s.bbox[2] * unit + ov))), r1 = std::min(K - 1, int(std::floor(s.bbox[3] * unit + ov)));
    rect[0] = c0, rect[1] = c1, rect[2] = r0, rect[3] = r1;
    const int first_col = std::max(c0, clip[0]), last_col = std::min(c1, clip[1]);
    const int first_row = std::max(r0, clip[2]), last_row = std::min(r1, clip[3]);
    if (first_col > last_col || first_row > last_row) return;
    const float Q = float(view.fixed_scale);
    // Sub-sample (i, j) sits at ((2i + 1) / 8, (2j + 1) / 8) of its pixel: lanes i + 4 j of two
    // registers, rows 0-1 and 2-3.
    using simd::i16x8;
    const i16x8 odd_i(1, 3, 5, 7, 1, 3, 5, 7);
    const i16x8 odd_j0(1, 1, 1, 1, 3, 3, 3, 3), odd_j1(5, 5, 5, 5, 7, 7, 7, 7);
    const i16x8 skip_cols = i16x8::splat(int16_t(first_col - c0)), skip_rows = i16x8::splat(int16_t(first_row - r0));
    i16x8 lo[3], hi[3], dcol[3], drow[3];
    for (int k = 0; k < 3; ++k) {
        const float g = float(s.slab_g[k]), h = float(s.slab_h[k]);
        const float base = (float(view.e[k]) * rho + s.slab_eps) * Q + g * (float(c0) - ou) + h * (float(r0) - ov);
        const i16x8 b = i16x8::splat(int16_t(simd::roundToInt32(base)));  // nearest
        dcol[k] = i16x8::splat(s.slab_g[k]);
        drow[k] = i16x8::splat(s.slab_h[k]);
        const i16x8 skipped = dcol[k] * skip_cols + drow[k] * skip_rows;
        const i16x8 start = (b + skipped) + i16x8::splat(s.slab_g8[k]) * odd_i;
        const i16x8 down = i16x8::splat(s.slab_h8[k]);
        lo[k] = start + down * odd_j0;
        hi[k] = start + down * odd_j1;
    }
    const i16x8 width = i16x8::splat(s.slab_width);
    for (int row = first_row; row <= last_row; ++row) {
        i16x8 x0 = lo[0], x1 = hi[0], y0 = lo[1], y1 = hi[1], z0 = lo[2], z1 = hi[2];
        for (int col = first_col; col <= last_col; ++col) {
            visit(row, col, simd::signMask(inSlabs(x0, y0, z0, width), inSlabs(x1, y1, z1, width)));
            x0 = x0 + dcol[0], x1 = x1 + dcol[0];
            y0 = y0 + dcol[1], y1 = y1 + dcol[1];
            z0 = z0 + dcol[2], z1 = z1 + dcol[2];
        }
        for (int k = 0; k < 3; ++k) lo[k] = lo[k] + drow[k], hi[k] = hi[k] + drow[k];
    }
}

ISOPLANE_SIMD_KERNELS_END
}  // namespace isoplane

// SPDX-License-Identifier: BSD-3-Clause
// The band loop's occlusion tests (render/cpu/band_loop.h): whether a block's pixel rectangle, or
// a cell's footprint, is finished in the finished-pixel map (traversal.h: one byte per pixel, 1
// once alpha = 1 exactly). A finished pixel takes no more light ('add', composite.h) and no more
// sub-samples (coverage, coverage.h), so whatever lies behind it cannot change the image: skipping
// it leaves the image unchanged. The map is read sixteen (a rectangle's or a footprint's row) or
// four (a footprint row of at most four pixels) bytes at a time, which is why it is a byte map and
// why its rows are padded (finished_stride).
// Internal to the renderer.
#pragma once

#include <cstdint>
#include <cstring>

#include "common/simd.h"
#include "render/camera/projection_table.h"
#include "render/renderer.h"

namespace isoplane {

ISOPLANE_SIMD_KERNELS_BEGIN
// Whether every pixel of rows r0..r1 and columns c0..c1 (inclusive) is finished, sixteen pixels
// per compare. finished: the map's first row, stride bytes a row; each row readable 16 bytes past
// c1 (the map's padding).
inline bool rectFinished(const uint8_t* finished, size_t stride, int r0, int r1, int c0, int c1) {
    const simd::u8x16 zero = simd::u8x16::zero();
    for (int row = r0; row <= r1; ++row) {
        const uint8_t* p = finished + size_t(row) * stride;
        for (int col = c0; col <= c1; col += 16) {
            const int left = c1 - col + 1;
            const uint32_t keep = left >= 16 ? 0xffffu : (1u << left) - 1;
            if (simd::signMask(simd::equal(simd::u8x16::load(p + col), zero)) & keep) return false;
        }
    }
    return true;
}

// Whether every pixel the cell can write is finished already: the K x K footprint at its first
// pixel (fu, fv), with its marker in sub-pixel bin (sx, sy) of P, lying inside the map. 'add'
// writes only the pixels with a non-zero share of P; a coverage polygon, dilated, may reach any
// pixel of a footprint larger than 4 (for K <= 4 P's cover masks already hold the dilation; a
// projection without cover masks, a perspective box's, has every pixel read). The
// centre pixel first: when it is open (the common case on a surface seen for the first time) the
// others are not read.
template <class Op>
[[gnu::always_inline]] inline bool footprintFinished(const uint8_t* fin_map, size_t fs, const CellProjection& P, int fu, int fv, int sx,
                              int sy) {
    const int K = P.K;
    if (!fin_map[size_t(fv + K / 2) * fs + size_t(fu + K / 2)]) return false;
    const uint8_t* f = fin_map + size_t(fv) * fs + size_t(fu);
    bool open = false;
    if (K <= 4 && !P.cover.empty()) {
        // Four map bytes per row against the footprint row's cover mask.
        const uint32_t* cov = P.covers(sx, sy);
        uint32_t missing = 0;
        for (int rr = 0; rr < K; ++rr, f += fs) {
            uint32_t done;
            std::memcpy(&done, f, 4);
            missing |= cov[rr] & ~done;
        }
        open = missing != 0;
    } else if constexpr (!Op::kDrawsPolygons) {
        const float* frac = P.fractions(sx, sy);
        for (int rr = 0; rr < K; ++rr, f += fs, frac += K)
            for (int cc = 0; cc < K; ++cc) open |= (frac[cc] > 0) & (f[cc] == 0);
    } else if (K <= 16) {
        // Sixteen map bytes a row (the padding keeps the read in the map) and their least per
        // column, then one compare for the footprint: every cell whose centre pixel is finished
        // comes here, and behind an opaque layer most cells do.
        simd::u8x16 least = simd::u8x16::load(f);
        for (int rr = 1; rr < K; ++rr) least = simd::min(least, simd::u8x16::load(f += fs));
        open = (simd::signMask(simd::equal(least, simd::u8x16::zero())) & ((1u << K) - 1)) != 0;
    } else {
        for (int rr = 0; rr < K; ++rr, f += fs)
            for (int cc = 0; cc < K; ++cc) open |= f[cc] == 0;
    }
    return !open;
}
ISOPLANE_SIMD_KERNELS_END

}  // namespace isoplane

// SPDX-License-Identifier: BSD-3-Clause
// The coverage composite's plain blocks with the AVX2 masks where real normals' colours are made
// eight cells at a time (render/cpu/fragment_colors_avx2.h): CoverageAvx2's drawing
// (render/cpu/composite_coverage_avx2.h) with the colours ready before the masks; it reads
// CoverageComposite's members (render/cpu/composite_coverage.h). Internal to the renderer.
#pragma once

#include <algorithm>

#include "render/cpu/composite_coverage.h"
#include "render/cpu/fragment_colors_avx2.h"

namespace isoplane {

#if ISOPLANE_MASKS_AVX2
// BlockWrites::write of the n pixels listed as AddingPixelWords lists them (the position above
// the added sub-samples): the same stores with the same values.
[[gnu::always_inline]] inline void writeWords(const BlockWrites& b, const CellWork& w, const uint32_t* listed, int n,
                                              uint32_t color) {
    const simd::f32x4 rgb1 = unpackColor(color);
    const int64_t first = int64_t(w.fv) * b.W + w.fu;
    uint16_t* const cov = b.coverage + first;
    float* const px = b.pixels + 4 * first;
    uint8_t* const f = b.fin + int64_t(w.fv) * b.fs + w.fu;
    for (int i = 0; i < n; ++i) {
        const int64_t rr = listed[i] >> 20, cc = (listed[i] >> 16) & 15;
        const uint32_t added = listed[i] & kCoverageFull;
        const int64_t p = rr * b.W + cc;
        const uint32_t now = cov[p] | added;
        cov[p] = uint16_t(now);
        CoverageOperator::composite(px + 4 * p, rgb1, added, now == kCoverageFull);
        f[rr * b.fs + cc] |= uint8_t(now == kCoverageFull);
    }
}

template <class C>
struct CoverageColorsAvx2 {
    // CoverageAvx2::drawCells of a plain block (writes with a finished-pixel map) whose colours
    // are CentralShading's: eight cells' colours made together (interiorColors8) before their
    // fragments are drawn, whether or not they add a sub-sample (two in three do): that costs
    // less than the one-fragment form for those that do.
    [[gnu::target("avx2"), gnu::noinline]] static void drawCells(C& c, const CellWork* work, int drawn,
                                                                 const FragmentViewConstants& constants,
                                                                 const BlockWrites& writes,
                                                                 const CentralShading& shading) {
        NormalLanes8 lanes(shading.data, shading.dims);
        const InteriorCells interiorCell(shading.dims);
        for (int k0 = 0; k0 < drawn; k0 += 8) {
            const int m = std::min(8, drawn - k0);
            int interior = 0;  // bit i: lanes holds cell k0 + i
            for (int i = 0; i < m; ++i) {
                const DrawnCell& d = c.drawn_[size_t(k0 + i)];
                const CellWork& w = work[d.cell];
                if (d.shape->refine || !interiorCell(w)) continue;
                lanes.set(i, w, d.shape->normal, d.rho);
                interior |= 1 << i;
            }
            uint32_t color[8];
            const int made =
                interior ? interiorColors8(lanes, shading.inv_spacing, *shading.shading, m, color) & interior : 0;
            for (int i = 0; i < m; ++i) {
                const DrawnCell& d = c.drawn_[size_t(k0 + i)];
                const CellWork& w = work[d.cell];
                if (d.shape->refine) {
                    c.c_.cells_refined += w.own;
                    c.c_.cells_changing += c.compositeSubcells(w);
                    continue;
                }
                int clip[4];
                footprintClip(w, c.W_, c.band_lo_, c.band_hi_, clip);
                uint32_t listed[kMaxFootprint * kMaxFootprint];
                const int n = listAddingWordsAvx2(constants, *d.shape, d.rho, c.P_.K, w.frac_u, w.frac_v,
                                                  w.inside ? nullptr : clip, c.t_.coverage,
                                                  int64_t(w.fv) * c.W_ + w.fu, c.W_, listed);
                if (n == 0) continue;
                // Outside the lanes (a cell on the volume's border, or a zero normal): the
                // one-fragment form.
                writeWords(writes, w, listed, n,
                           made >> i & 1 ? color[i]
                                         : c.normals_.fragmentColor(w, d.entry, d.shape, d.rho, nullptr, false));
                c.c_.cells_changing += 1;
            }
        }
    }
};
#endif

}  // namespace isoplane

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
                const int n = listAddingPixelsAvx2<AddingPixelWords>(
                    constants, *d.shape, d.rho, c.P_.K, w.frac_u, w.frac_v, w.inside ? nullptr : clip, c.t_.coverage,
                    int64_t(w.fv) * c.W_ + w.fu, c.W_, listed);
                if (n == 0) continue;
                // Outside the lanes (a cell on the volume's border, or a zero normal): the
                // one-fragment form.
                writes.write<AddingPixelWords>(
                    w, listed, n,
                    made >> i & 1 ? color[i] : c.normals_.fragmentColor(w, d.entry, d.shape, d.rho, nullptr, false));
                c.c_.cells_changing += 1;
            }
        }
    }
};
#endif

}  // namespace isoplane

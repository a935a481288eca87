// SPDX-License-Identifier: BSD-3-Clause
// The coverage composite's drawing with the AVX-512 masks (render/fragment_masks_avx512.h):
// CoverageAvx2's (render/cpu/composite_coverage.h) with the plain fragments' first pass compiled
// for AVX-512BW, AVX-512VL and BMI, everything it inlines with it. Internal to the renderer.
#pragma once

#include "render/cpu/composite_coverage.h"
#include "render/fragment_masks_avx512.h"

namespace isoplane {

#if ISOPLANE_MASKS_AVX512
template <class C>
struct CoverageAvx512 {
    // CoverageAvx2::drawCells with the AVX-512 masks for the plain fragments; the other cells
    // drawn by CoverageAvx2's own functions (the cut masks stay AVX2's).
    [[gnu::target(ISOPLANE_AVX512_TARGET), gnu::noinline]] static void drawCells(C& c, const CellWork* work, int drawn) {
        const CoverageView& view = *c.t_.coverage_view;
        const FragmentViewConstants constants(view);
        const BlockWrites writes = CoverageAvx2<C>::blockWrites(c);
        // Neither magnified nor cut, as nearly every block is: its cells need no other test than
        // the refinement's (the members would be loaded again for every cell).
        const bool plain = !c.magnified_ && !c.t_.cut;
        for (int k = 0; k < drawn; ++k) {
            const DrawnCell& d = c.drawn_[size_t(k)];
            const CellWork& w = work[d.cell];
            if (d.shape->refine) {
                c.c_.cells_refined += w.own;
                c.c_.cells_changing += c.compositeSubcells(w);
            } else if (!plain && (c.magnified_ || (c.t_.cut && w.cut))) {
                CoverageAvx2<C>::drawCutOrMagnified(c, w, view, constants, d);
            } else if (!plain && c.t_.cut && d.shape->back_side) {
                CoverageAvx2<C>::drawExposedBack(c, w, constants, *d.shape, d.rho, d.entry);
            } else {
                drawPlain(c, w, constants, *d.shape, d.rho, d.entry, writes, false);
            }
        }
    }
    // CoverageAvx2::drawBoxCells with these masks.
    [[gnu::target(ISOPLANE_AVX512_TARGET), gnu::noinline]] static void drawBoxCells(C& c, const CellWork* work,
                                                                                   int drawn) {
        const FragmentViewConstants constants(c.block_.view);
        const BlockWrites writes = CoverageAvx2<C>::blockWrites(c);
        for (int k = 0; k < drawn; ++k) {
            const DrawnCell& d = c.drawn_[size_t(k)];
            drawPlain(c, work[d.cell], constants, *d.shape, d.rho, d.entry, writes, d.back);
        }
    }
    // CoverageAvx2::drawPlain with these masks: the same list, the same writes.
    [[gnu::target(ISOPLANE_AVX512_TARGET), gnu::always_inline]] static void drawPlain(
        C& c, const CellWork& w, const FragmentViewConstants& constants, const FragmentShape& shape, float rho,
        uint32_t e, const BlockWrites& writes, bool back) {
        int clip[4];
        footprintClip(w, c.W_, c.band_lo_, c.band_hi_, clip);
        uint32_t listed[kMaxFootprint * kMaxFootprint];
        const int n = listAddingPixelsAvx512(constants, shape, rho, c.P_.K, w.frac_u, w.frac_v,
                                             w.inside ? nullptr : clip, c.t_.coverage, int64_t(w.fv) * c.W_ + w.fu,
                                             c.W_, listed);
        CoverageAvx2<C>::writePlain(c, w, shape, rho, e, listed, n, writes, back);
    }
};
#endif

}  // namespace isoplane

// SPDX-License-Identifier: BSD-3-Clause
// The coverage composite's drawing with the AVX2 masks (render/fragment_masks_avx2.h):
// CoverageComposite's (render/cpu/composite_coverage.h) drawn cells, compiled for AVX2 with all
// it inlines, so that the masks' target-specific functions inline into its loops. Internal to
// the renderer.
#pragma once

#include "render/cpu/composite_coverage.h"

namespace isoplane {

#if ISOPLANE_MASKS_AVX2
template <class C>
struct CoverageAvx2 {
    // compositeBlock's drawing of its drawn cells; refined cells, magnified views and the cut
    // fragments of a cut-away frame as drawFragment draws them. A cut-away frame's other cells
    // are plain fragments or back sides inside the region, the same bits as drawCutFragment's.
    [[gnu::target("avx2"), gnu::noinline]] static void drawCells(C& c, const CellWork* work, int drawn) {
        const CoverageView& view = *c.t_.coverage_view;
        const FragmentViewConstants constants(view);
        const BlockWrites writes = blockWrites(c);
        // Neither magnified nor cut, as nearly every block is: its cells need no other test than
        // the refinement's (the members would be loaded again for every cell).
        const bool plain = !c.magnified_ && !c.t_.cut;
        const CentralShading shading = c.normals_.centralShading();
        if (plain && writes.fin && shading.data)
            return CoverageColorsAvx2<C>::drawCells(c, work, drawn, constants, writes, shading);
        // drawCells runs for orthographic blocks only (a perspective box's are drawBoxCells').
        if (plain && writes.fin)
            if (NormalShading* kept = c.normals_.keptHeadlights())
                return CoverageColorsAvx2<C>::drawKeptCells(c, work, drawn, constants, writes, *kept);
        for (int k = 0; k < drawn; ++k) {
            const DrawnCell& d = c.drawn_[size_t(k)];
            const CellWork& w = work[d.cell];
            if (d.shape->refine) {
                c.c_.cells_refined += w.own;
                c.c_.cells_changing += c.compositeSubcells(w);
            } else if (!plain && (c.magnified_ || (c.t_.cut && w.cut))) {
                drawCutOrMagnified(c, w, view, constants, d);
            } else if (!plain && c.t_.cut && d.shape->back_side) {
                drawExposedBack(c, w, constants, *d.shape, d.rho, d.entry);
            } else {
                drawPlain(c, w, constants, *d.shape, d.rho, d.entry, writes, false);
            }
        }
    }
    // A magnified cell's fragment as drawFragment draws it, else the fragment of a cut-away
    // frame's cell the region's boundary crosses (drawCut). Out of line: the common loop above
    // stays as small as it is without them.
    [[gnu::target("avx2"), gnu::noinline]] static void drawCutOrMagnified(C& c, const CellWork& w,
                                                                          const CoverageView& view,
                                                                          const FragmentViewConstants& constants,
                                                                          const DrawnCell& d) {
        if (c.magnified_) return c.drawFragment(w, view, *d.shape, d.rho, d.entry);
        drawCut(c, w, view, constants, *d.shape, d.rho, d.entry);
    }
    // A fragment of a cut-away frame whose cell the region's boundary crosses, as drawCutFragment
    // draws it (not magnified), with the AVX2 cut masks (render/cpu/cut_masks_avx2.h).
    [[gnu::target("avx2"), gnu::always_inline]] static void drawCut(C& c, const CellWork& w, const CoverageView& view,
                                                                     const FragmentViewConstants& constants,
                                                                     const FragmentShape& shape, float rho, uint32_t e) {
        CutFragmentPlan p;
        const CutDraw how = planCutFragment(c.t_, c.c_, c.normals_, c.P_.K, c.W_, w, view, shape, rho, p);
        if (how == CutDraw::None) return;
        int clip[4];
        footprintClip(w, c.W_, c.band_lo_, c.band_hi_, clip);
        const int* const clipped = w.inside ? nullptr : clip;
        const int64_t first = int64_t(w.fv) * c.W_ + w.fu;
        uint32_t listed[kMaxFootprint * kMaxFootprint];
        const int n = how == CutDraw::Plain
                          ? listAddingPixelsAvx2(constants, *p.shape, p.rho, c.P_.K, w.frac_u, w.frac_v, clipped,
                                                 c.t_.coverage, first, c.W_, listed)
                          : listCutAddingPixelsAvx2(constants, *p.shape, p.rho, c.P_.K, w.frac_u, w.frac_v, clipped,
                                                    p.cut, c.t_.coverage, first, c.W_, listed);
        if (n == 0) return;
        // The colour stays the tuple plane's, as drawCutFragment's.
        c.writeListed(w, listed, n, c.normals_.fragmentColor(w, e, &shape, rho, nullptr, shape.back_side != 0));
        c.c_.cells_changing += 1;
    }
    // The block's writes where they are BlockWrites' (fin non-null), else fin nullptr.
    [[gnu::always_inline]] static BlockWrites blockWrites(const C& c) {
        return {c.t_.coverage, c.pixels_, c.log_ ? nullptr : c.fin_map_, c.W_, int64_t(c.t_.finished_stride)};
    }
    // A back side of a cut-away frame whose cell the region's boundary does not cross: its masks
    // kept at the sub-samples the cut exposes only, in one colour, as drawCutFragment draws it.
    [[gnu::target("avx2"), gnu::noinline]] static void drawExposedBack(C& c, const CellWork& w,
                                                                       const FragmentViewConstants& constants,
                                                                       const FragmentShape& shape, float rho, uint32_t e) {
        c.c_.cells_inside += w.own;
        int clip[4], rect[4];
        footprintClip(w, c.W_, c.band_lo_, c.band_hi_, clip);
        const int64_t W = c.W_, first = int64_t(w.fv) * W + w.fu;
        const uint16_t* const exposed = c.t_.exposed + first;
        const uint16_t* const coverage = c.t_.coverage + first;
        uint32_t listed[kMaxFootprint * kMaxFootprint];
        size_t n = 0;
        forFragmentMasksAvx2(constants, shape, rho, c.P_.K, w.frac_u, w.frac_v, w.inside ? nullptr : clip, rect,
                             [&](int rr, int cc, uint32_t m) {
                                 const int64_t p = rr * W + cc;
                                 const uint32_t add = m & exposed[p] & ~uint32_t(coverage[p]);
                                 listed[n] = add << 8 | uint32_t(rr * 16 + cc);
                                 n += add != 0;
                             });
        if (n == 0) return;
        c.writeListed(w, listed, int(n), c.normals_.fragmentColor(w, e, &shape, rho, nullptr, true));
        c.c_.cells_changing += 1;
    }
    // A perspective box's drawn cells (compositeBoxCells), plain fragments in the box's view,
    // with the AVX-512 masks where they are the kernel.
    [[gnu::target("avx2"), gnu::noinline]] static void drawBoxCells(C& c, const CellWork* work, int drawn) {
#if ISOPLANE_MASKS_AVX512
        if (c.kernel_ == MaskKernel::Avx512) return CoverageAvx512<C>::drawBoxCells(c, work, drawn);
#endif
        const FragmentViewConstants constants(c.block_.view);
        const BlockWrites writes = blockWrites(c);
        for (int k = 0; k < drawn; ++k) {
            const DrawnCell& d = c.drawn_[size_t(k)];
            drawPlain(c, work[d.cell], constants, *d.shape, d.rho, d.entry, writes, d.back);
        }
    }
    // A fragment neither refined, cut nor magnified; a perspective frame's shaded along its box.
    [[gnu::target("avx2"), gnu::always_inline]] static void drawPlain(C& c, const CellWork& w,
                                                                      const FragmentViewConstants& constants,
                                                                      const FragmentShape& shape, float rho, uint32_t e,
                                                                      const BlockWrites& writes, bool back) {
        int clip[4];
        footprintClip(w, c.W_, c.band_lo_, c.band_hi_, clip);
        uint32_t listed[kMaxFootprint * kMaxFootprint];
        const int n = listAddingPixelsAvx2(constants, shape, rho, c.P_.K, w.frac_u, w.frac_v, w.inside ? nullptr : clip,
                                           c.t_.coverage, int64_t(w.fv) * c.W_ + w.fu, c.W_, listed);
        writePlain(c, w, shape, rho, e, listed, n, writes, back);
    }
    // drawPlain's second pass: the n listed pixels (n may be 0) take the fragment's colour.
    [[gnu::always_inline]] static void writePlain(C& c, const CellWork& w, const FragmentShape& shape, float rho,
                                                  uint32_t e, const uint32_t* listed, int n, const BlockWrites& writes,
                                                  bool back) {
        if (n == 0) return;
        std::array<double, 3> dir;
        const std::array<double, 3>* along = c.along_ ? perspectiveCellDirection(c.t_, w, dir) : nullptr;
        const uint32_t color = c.normals_.fragmentColor(w, e, &shape, rho, along, back);
        if (writes.fin) writes.write<AddingPixelList>(w, listed, n, color);
        else c.writeListed(w, listed, n, color);
        c.c_.cells_changing += 1;
    }
};
#endif

}  // namespace isoplane

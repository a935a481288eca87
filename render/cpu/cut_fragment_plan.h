// SPDX-License-Identifier: BSD-3-Clause
// What a frame with a cut-away (render/cutaway.h) draws of one cell's fragment: nothing, the
// plain fragment, or the fragment with its cut masks, and with which plane. Planned apart from
// the drawing so that the coverage composite's two mask kernels (render/cpu/composite_coverage.h)
// draw the same fragments of the same cells. Internal to the renderer.
#pragma once

#include <algorithm>
#include <array>
#include <climits>
#include <cstddef>
#include <cstdint>

#include "render/coverage.h"
#include "render/cpu/band_context.h"
#include "render/cpu/cut_cell_plane.h"
#include "render/cutaway.h"
#include "render/stats/render_stats.h"
#include "render/traversal.h"

namespace isoplane {

// How a cut frame draws a cell: not at all, as a plain fragment, or with its cut masks.
enum class CutDraw { None, Plain, Masked };

// The fragment planned: shape and rho (shape may point at real's), and, drawn Masked, its cut.
struct CutFragmentPlan {
    const FragmentShape* shape = nullptr;
    float rho = 0;
    FragmentCut cut;
    CutCellPlane real;
};

// Plans cell w's fragment of tuple_shape (offset tuple_rho) in a frame with the cut-away t.cut:
// the cut part removed, and a back side drawn only where the cut exposes it (t.exposed, rows W
// pixels apart); a cell the cut crosses drawn with the plane of its real samples
// (cut_cell_plane.h, the samples normals.cellValues gives), the tuple's elsewhere. Counts the
// cell's cut statistics in c. K: the footprint's side in pixels. p must not be copied while
// p.shape may point at p.real.
template <class Normals>
inline CutDraw planCutFragment(const Traversal& t, BandCounters& c, const Normals& normals, int K, int64_t W,
                               const CellWork& w, const CoverageView& view, const FragmentShape& tuple_shape,
                               float tuple_rho, CutFragmentPlan& p) {
    const bool back = tuple_shape.back_side != 0;
    p.shape = &tuple_shape;
    p.rho = tuple_rho;
    if (!w.cut && !back) return CutDraw::Plain;
    c.cells_inside += back && w.own;
    if (w.cut) {
        c.cells_cut += w.own;
        const std::array<size_t, 3> cell{w.x + t.global_origin[0], w.y + t.global_origin[1], w.z + t.global_origin[2]};
        if (back && cellBeyondCut(*t.cut, cell)) return CutDraw::None;
        float v[8], iso;
        normals.cellValues(w, v, &iso);
        if (cutCellPlane(view, v, iso, back, &p.real)) p.shape = &p.real.shape, p.rho = p.real.rho;
        p.cut = fragmentCut(*t.cut, view, p.shape->normal, p.rho, cell, w.frac_u, w.frac_v, K);
        if (p.cut.none) return CutDraw::None;
        // Every half-space holds over the footprint: the uncut fragment's masks.
        if (p.cut.count == 0 && !back) return CutDraw::Plain;
    }
    // Here a cut without half-spaces is a back side's, whose exposure the masks read.
    if (back) {
        p.cut.exposed = t.exposed + int64_t(w.fv) * W + w.fu;
        p.cut.exposed_stride = W;
    }
    return CutDraw::Masked;
}

// Whether any sub-sample of the rectangle [c0, c1] x [r0, r1] of the image (W pixels wide) is
// exposed (exposed) and not covered yet (coverage).
inline bool exposureOpen(const uint16_t* exposed, const uint16_t* coverage, int W, int c0, int c1, int r0, int r1) {
    for (int row = r0; row <= r1; ++row) {
        const int64_t at = int64_t(row) * W;
        uint32_t open = 0;
        for (int col = c0; col <= c1; ++col) open |= uint32_t(exposed[at + col] & ~coverage[at + col]);
        if (open) return true;
    }
    return false;
}

// Whether no back side among the count cells of work (one block's) can add a sub-sample: every
// sub-sample the cut exposes (t.exposed) in the rectangle of their K x K footprints, within the
// image (W pixels wide) and the band's rows band_lo .. band_hi - 1, is covered already. A cut
// frame draws back sides at exposed sub-samples only (planCutFragment, and the AVX2 kernel's
// back sides alike), so then the block's back sides change no pixel and need no plane or mask.
// first: a back side among them, whose own footprint is looked at first (where a back side is
// about to be drawn, an open sub-sample is likeliest).
inline bool exposureCovered(const Traversal& t, const CellWork* work, int count, const CellWork& first, int K, int W,
                            int band_lo, int band_hi) {
    if (!t.exposed || count == 0) return false;
    const auto clipped = [&](int& c0, int& c1, int& r0, int& r1) {
        c0 = std::max(c0, 0), c1 = std::min(c1 + K - 1, W - 1);
        r0 = std::max(r0, band_lo), r1 = std::min(r1 + K - 1, band_hi - 1);
    };
    int c0 = first.fu, c1 = first.fu, r0 = first.fv, r1 = first.fv;
    clipped(c0, c1, r0, r1);
    if (exposureOpen(t.exposed, t.coverage, W, c0, c1, r0, r1)) return false;
    c0 = INT_MAX, c1 = INT_MIN, r0 = INT_MAX, r1 = INT_MIN;
    for (int k = 0; k < count; ++k) {
        c0 = std::min(c0, work[k].fu), c1 = std::max(c1, work[k].fu);
        r0 = std::min(r0, work[k].fv), r1 = std::max(r1, work[k].fv);
    }
    clipped(c0, c1, r0, r1);
    return !exposureOpen(t.exposed, t.coverage, W, c0, c1, r0, r1);
}

}  // namespace isoplane

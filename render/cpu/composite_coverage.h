// SPDX-License-Identifier: BSD-3-Clause
// The coverage composite step (coverage.h): each visible cell's fragment, the polygon where its
// plane crosses the dilated cell, as 16 sub-sample masks over its footprint, united with each
// pixel's mask; the sub-samples it adds take its colour, so a pixel's colour is the mean of its
// sub-samples' and its alpha reaches exactly 1 with the last one. A refined cell's sub-cells
// (render/cpu/refinement.h) are drawn the same way at half size. Internal to the renderer.
#pragma once

#include <array>
#include <cstdint>

#include "common/simd.h"
#include "render/composite.h"
#include "render/cpu/entries.h"
#include "render/cpu/real_normals.h"
#include "render/cpu/refinement.h"
#include "render/fragment_masks.h"
#include "render/ops/coverage.h"

namespace isoplane {

// The largest footprint side buildCellProjection accepts (render/camera/projection_table.h).
constexpr int kMaxFootprint = 16;

template <class T>
class CoverageComposite {
public:
    CoverageComposite(const BandContext& ctx, const T* data)
        : t_(ctx.t), c_(ctx.c), log_(ctx.log), P_(ctx.P), pixels_(ctx.pixels), W_(ctx.W), band_lo_(ctx.band_lo),
          band_hi_(ctx.band_hi), fin_map_(ctx.fin_map), entries_(ctx), normals_(ctx.t, data) {}

    // The entries the block's cells read, to refresh before compositeBlock.
    EntryResolver<CoverageOperator>& entries() { return entries_; }

    // Composites the block's count cells of work in traversal order. The entries and plane
    // offsets first, for the whole block: a cell's offset is a chain of three divisions, and
    // cells taken one after the other overlap theirs, which a cell followed by its masks does not.
    void compositeBlock(const CellWork* work, int count) {
        const CoverageView& view = *t_.coverage_view;
        // The block's shapes are spread over the pool: start their loads together.
        for (int k = 0; k < count; ++k) t_.intensity->prefetchShape(work[k].slot);
        int drawn = 0;
        for (int k = 0; k < count; ++k) {
            const CellWork& w = work[k];
            float alpha_total = 0;
            uint32_t e;
            if (!entries_.visibleEntry(w, &e, &alpha_total)) continue;
            const FragmentShape& shape = t_.intensity->shape(w.slot);
            Drawn& d = drawn_[size_t(drawn++)];
            d.cell = k, d.entry = e;
            d.rho = shape.refine || t_.surface_cells ? w.offset : planeOffset(shape, w.value, w.iso);
        }
        for (int k = 0; k < drawn; ++k) {
            const Drawn& d = drawn_[size_t(k)];
            const CellWork& w = work[d.cell];
            const FragmentShape& shape = t_.intensity->shape(w.slot);
            if (shape.refine) {
                c_.cells_refined += w.own;
                c_.cells_changing += compositeSubcells(w);
                continue;
            }
            const float rho = d.rho;
            const uint32_t e = d.entry;
            auto colorOf = [&] { return normals_.fragmentColor(w, e, &shape, rho); };
            if (t_.cut && w.cut) {
                c_.cells_cut += w.own;
                const std::array<size_t, 3> cell{w.x + t_.global_origin[0], w.y + t_.global_origin[1],
                                                 w.z + t_.global_origin[2]};
                const FragmentCut cut = fragmentCut(*t_.cut, view, shape.normal, rho, cell, w.frac_u, w.frac_v);
                c_.cells_changing += uniteFragment(w, view, shape, rho, w.frac_u, w.frac_v, colorOf, &cut);
                continue;
            }
            c_.cells_changing += uniteFragment(w, view, shape, rho, w.frac_u, w.frac_v, colorOf);
        }
    }

private:
    // Unites the masks of the fragment n.x = rho (shape, marker position fu, fv) with those of the
    // pixels in the image and the band (a finished pixel is full, so its mask adds nothing); the
    // sub-samples it adds take the packed colour colorOf() returns. In two passes: first what
    // each pixel's mask adds, with no branch; then, only when something is added, the colour and
    // the writes. Most fragments behind the front surface add nothing, and which pixel of a
    // footprint gains a sub-sample follows no pattern a branch predictor learns. Without pixel
    // events each pixel is written without a branch on its mask (one it adds nothing to is
    // written back unchanged). With cut, only the sub-samples it keeps (cutaway.h). Returns
    // whether a pixel changed.
    template <class ColorOf>
    bool uniteFragment(const CellWork& w, const CoverageView& view, const FragmentShape& shape, float rho, float fu,
                       float fv, ColorOf&& colorOf, const FragmentCut* cut = nullptr) {
        const int clip[4] = {-w.fu, W_ - 1 - w.fu, band_lo_ - w.fv, band_hi_ - 1 - w.fv};
        int rect[4];
        // Locals: the pixel stores below may alias anything read through a member.
        uint16_t* const coverage = t_.coverage;
        const size_t W = size_t(W_);
        const size_t first = size_t(w.fv) * W + size_t(w.fu);
        uint16_t added[kMaxFootprint * kMaxFootprint];
        int n = 0;
        uint32_t any_added = 0;
        forFragmentMasks(view, shape, rho, P_.K, fu, fv, clip, rect, [&](int rr, int cc, uint32_t m) {
            if (cut) m &= cut->mask(rr, cc);
            const uint32_t add = m & ~uint32_t(coverage[first + size_t(rr) * W + size_t(cc)]);
            added[n++] = uint16_t(add);
            any_added |= add;
        });
        if (!any_added) return false;
        const uint32_t color = colorOf();
        const simd::f32x4 rgb1 = unpackColor(color);
        const int col0 = std::max(rect[0], clip[0]), col1 = std::min(rect[1], clip[1]);
        const int row0 = std::max(rect[2], clip[2]), row1 = std::min(rect[3], clip[3]);
        int i = 0;
        for (int rr = row0; rr <= row1; ++rr)
            for (int cc = col0; cc <= col1; ++cc, ++i) {
                const size_t p = first + size_t(rr) * W + size_t(cc);
                if (log_) {
                    if (added[i]) compositeSubsamples(p, w.fu + cc, w.fv + rr, coverage[p], added[i], color, rgb1);
                } else {
                    compositeSubsamplesAlways(p, w.fu + cc, w.fv + rr, coverage[p], added[i], rgb1);
                }
            }
        return true;
    }

    // Pixel p = (col, row), whose mask was had: the sub-samples added take the colour.
    void compositeSubsamples(size_t p, int col, int row, uint32_t had, uint32_t added, uint32_t color, simd::f32x4 rgb1) {
        const uint32_t now = had | added;
        t_.coverage[p] = uint16_t(now);
        if (log_) log_->push_back({uint32_t(p), color, added});
        // Multiples of 1/16: alpha is exact and reaches exactly 1 with the last bit.
        CoverageOperator::composite(pixels_ + 4 * p, rgb1, added, now == kCoverageFull);
        if (now == kCoverageFull && fin_map_) fin_map_[size_t(row) * t_.finished_stride + size_t(col)] = 1;
    }

    // compositeSubsamples without a branch on the mask, which no predictor guesses (no pixel
    // events): a pixel it adds nothing to is written back unchanged (its colour plus 0, its mask,
    // its finished byte).
    void compositeSubsamplesAlways(size_t p, int col, int row, uint32_t had, uint32_t added, simd::f32x4 rgb1) {
        const uint32_t now = had | added;
        t_.coverage[p] = uint16_t(now);
        float* px = pixels_ + 4 * p;
        const simd::f32x4 share = simd::f32x4::splat(float(simd::popcount(added)) * (1.0f / 16.0f));
        const simd::f32x4 sum = simd::f32x4::load(px) + rgb1 * share;
        const simd::f32x4 full = simd::bitsToFloat(simd::i32x4(0, 0, 0, now == kCoverageFull ? -1 : 0));
        simd::select(full, simd::f32x4::splat(1.0f), sum).store(px);
        if (fin_map_) fin_map_[size_t(row) * t_.finished_stride + size_t(col)] |= uint8_t(now == kCoverageFull);
    }

    // The refined cell w drawn as its sub-cells in visibility order. Returns whether a pixel changed.
    bool compositeSubcells(const CellWork& w) {
        const CoverageView& cell_view = *t_.coverage_view;
        const CoverageView& view = *t_.subcell_view;
        SubcellLattice lattice;
        subcellLattice(w.value, lattice);
        bool changed = false;
        for (int k = 0; k < 8; ++k) {
            const std::array<int, 3> o = subcellOrigin(k, t_.d);
            float sv[8];
            subcellValues(lattice, o, sv);
            SubcellFragment f;
            if (!subcellFragment(t_, sv, w.iso, &f)) continue;
            const std::array<float, 2> shift = subcellShift(cell_view, o[0], o[1], o[2]);
            changed |= uniteFragment(w, view, f.shape, f.rho, w.frac_u + shift[0], w.frac_v + shift[1],
                                     [&] { return subcellColor(t_, f); });
        }
        return changed;
    }

    Traversal& t_;
    BandCounters& c_;
    std::vector<PixelEvent>* const log_;
    const CellProjection& P_;
    float* const pixels_;
    const int W_, band_lo_, band_hi_;
    uint8_t* const fin_map_;
    // A visible cell of the block being drawn: its index in the work list, entry and plane offset.
    struct Drawn {
        int cell;
        uint32_t entry;
        float rho;
    };
    std::array<Drawn, kWorkCells> drawn_;
    // Owned rather than referred to: one load less per cell on the hot path.
    EntryResolver<CoverageOperator> entries_;
    const RealNormals<T> normals_;
};

template <class T>
struct CompositeStep<CoverageOperator, T> {
    using type = CoverageComposite<T>;
};

}  // namespace isoplane

// SPDX-License-Identifier: BSD-3-Clause
// The coverage composite step (coverage.h): each visible cell's fragment, the polygon where its
// plane crosses the dilated cell, as 16 sub-sample masks over its footprint, united with each
// pixel's mask; the sub-samples it adds take its colour, so a pixel's colour is the mean of its
// sub-samples' and its alpha reaches exactly 1 with the last one. A refined cell's sub-cells
// (render/cpu/refinement.h) are drawn the same way at half size. Internal to the renderer.
#pragma once

#include <array>
#include <cmath>
#include <cstdint>

#include "common/simd.h"
#include "render/composite.h"
#include "render/cpu/entries.h"
#include "render/cpu/real_normals.h"
#include "render/cpu/refinement.h"
#include "render/fragment_masks.h"
#include "render/ops/coverage.h"

namespace isoplane {

template <class T>
class CoverageComposite {
public:
    CoverageComposite(const BandContext& ctx, const T* data)
        : t_(ctx.t), c_(ctx.c), log_(ctx.log), P_(ctx.P), block_(ctx.block),
          along_(ctx.t.perspective ? &ctx.block.d : nullptr), pixels_(ctx.pixels), W_(ctx.W), band_lo_(ctx.band_lo),
          band_hi_(ctx.band_hi), fin_map_(ctx.fin_map), entries_(ctx), normals_(ctx.t, data) {}

    // The entries the block's cells read, to refresh before compositeBlock.
    EntryResolver<CoverageOperator>& entries() { return entries_; }

    // Composites the block's count cells of work in traversal order.
    void compositeBlock(const CellWork* work, int count) {
        const CoverageView& view = t_.perspective ? block_.view : *t_.coverage_view;
        // The colour first when it is cheap: the entry's, or the shading of a kept normal.
        const bool eager = t_.surface_cells || t_.normals == NormalSource::Table;
        // The block's shapes are spread over the pool: start their loads together.
        if (!t_.perspective)
            for (int k = 0; k < count; ++k) t_.intensity->prefetchShape(work[k].slot);
        for (int k = 0; k < count; ++k) {
            const CellWork& w = work[k];
            float alpha_total = 0;
            uint32_t e;
            if (!entries_.visibleEntry(w, &e, &alpha_total)) continue;
            const FragmentShape& shape = entries_.shapeOf(w);
            if (shape.refine) {
                c_.cells_refined += w.own;
                c_.cells_changing += compositeSubcells(w);
                continue;
            }
            const float rho = t_.surface_cells ? w.offset : planeOffset(shape, w.value, w.iso);
            c_.cells_changing += uniteFragment(w, view, shape, rho, w.frac_u, w.frac_v, eager,
                                               [&] {
                                                   std::array<double, 3> dir;
                                                   const std::array<double, 3>* along = along_ ? cellDirection(w, dir) : nullptr;
                                                   return normals_.fragmentColor(w, e, &shape, rho, along, entries_.backSide());
                                               });
        }
    }

private:
    // A perspective frame's view direction at cell w's centre (its real normals are shaded along
    // it: the box's direction is off by up to the box's angular size), into dir.
    const std::array<double, 3>* cellDirection(const CellWork& w, std::array<double, 3>& dir) const {
        const PerspectiveFrame& f = *t_.perspective;
        const uint32_t c[3] = {w.x, w.y, w.z};
        double len2 = 0;
        for (int a = 0; a < 3; ++a) {
            dir[size_t(a)] = (double(c[a] + t_.global_origin[size_t(a)]) + 0.5) * f.spacing[size_t(a)] - f.camera.eye[size_t(a)];
            len2 += dir[size_t(a)] * dir[size_t(a)];
        }
        const double inv = 1 / std::sqrt(len2);
        for (double& x : dir) x *= inv;
        return &dir;
    }

    // Unites the masks of the fragment n.x = rho (shape, marker position fu, fv) with those of the
    // pixels in the image and the band (a finished pixel is full, so its mask adds nothing); the
    // sub-samples it adds take the packed colour colorOf() returns. With eager, the colour is
    // asked for first and each pixel is written without a branch on its mask; else only once a
    // mask adds a sub-sample (most fragments behind the front surface add none, and shading may
    // need a gradient). Returns whether a pixel changed.
    template <class ColorOf>
    bool uniteFragment(const CellWork& w, const CoverageView& view, const FragmentShape& shape, float rho, float fu,
                       float fv, bool eager, ColorOf&& colorOf) {
        const int clip[4] = {-w.fu, W_ - 1 - w.fu, band_lo_ - w.fv, band_hi_ - 1 - w.fv};
        int rect[4];
        uint32_t any_added = 0;
        bool have_color = eager;
        uint32_t color = eager ? colorOf() : 0;
        simd::f32x4 rgb1 = unpackColor(color);
        forFragmentMasks(view, shape, rho, P_.K, fu, fv, clip, rect, [&](int rr, int cc, uint32_t m) {
            const size_t p = size_t(w.fv + rr) * size_t(W_) + size_t(w.fu + cc);
            const uint32_t had = t_.coverage[p], added = m & ~had;
            any_added |= added;
            if (!have_color) {
                if (!added) return;
                color = colorOf();
                rgb1 = unpackColor(color);
                have_color = true;
            }
            if (log_ || !eager) {
                if (added) compositeSubsamples(p, w.fu + cc, w.fv + rr, had, added, color, rgb1);
                return;
            }
            compositeSubsamplesAlways(p, w.fu + cc, w.fv + rr, had, added, rgb1);
        });
        return any_added != 0;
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
            changed |= uniteFragment(w, view, f.shape, f.rho, w.frac_u + shift[0], w.frac_v + shift[1], false,
                                     [&] { return subcellColor(t_, f); });
        }
        return changed;
    }

    Traversal& t_;
    BandCounters& c_;
    std::vector<PixelEvent>* const log_;
    const CellProjection& P_;
    const BlockCamera& block_;  // a perspective frame's current box
    const std::array<double, 3>* const along_;  // its view direction for real normals, else nullptr
    float* const pixels_;
    const int W_, band_lo_, band_hi_;
    uint8_t* const fin_map_;
    // Owned rather than referred to: one load less per cell on the hot path.
    EntryResolver<CoverageOperator> entries_;
    const RealNormals<T> normals_;
};

template <class T>
struct CompositeStep<CoverageOperator, T> {
    using type = CoverageComposite<T>;
};

}  // namespace isoplane

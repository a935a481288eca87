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
#include "render/cpu/cut_cell_plane.h"
#include "render/cpu/cut_fragment_plan.h"
#include "render/cpu/cut_masks_avx2.h"
#include "render/cpu/entries.h"
#include "render/cpu/magnified_shading.h"
#include "render/cpu/pending_plane_offsets.h"
#include "render/cpu/real_normals.h"
#include "render/cpu/refinement.h"
#include "render/fragment_masks.h"
#include "render/fragment_masks_avx2.h"
#include "render/mask_kernel.h"
#include "render/ops/coverage.h"

namespace isoplane {

// The largest footprint side buildCellProjection accepts (render/camera/projection_table.h).
constexpr int kMaxFootprint = 16;

// A perspective frame's view direction at cell w's centre (its real normals are shaded along
// it: the box's direction is off by up to the box's angular size), into dir.
inline const std::array<double, 3>* perspectiveCellDirection(const Traversal& t, const CellWork& w,
                                                             std::array<double, 3>& dir) {
    const PerspectiveFrame& f = *t.perspective;
    const uint32_t c[3] = {w.x, w.y, w.z};
    double len2 = 0;
    for (int a = 0; a < 3; ++a) {
        dir[size_t(a)] = (double(c[a] + t.global_origin[size_t(a)]) + 0.5) * f.spacing[size_t(a)] - f.camera.eye[size_t(a)];
        len2 += dir[size_t(a)] * dir[size_t(a)];
    }
    const double inv = 1 / std::sqrt(len2);
    for (double& x : dir) x *= inv;
    return &dir;
}

// Where a fragment's pixel writes go, copied into locals of the writing loop: the stores may
// alias anything read through the composite's members. fin is the finished-pixel map, or one
// sink byte (fs = fin_col = 0) for a band without one.
struct FootprintWrites {
    uint16_t* coverage;
    float* pixels;
    uint8_t* fin;
    int64_t first, W, fs, fin_col, fin_first;
    std::vector<PixelEvent>* log;
    // Footprint pixel (rr, cc) gains the sub-samples added in colour rgb1 (color packed).
    [[gnu::always_inline]] void add(int64_t rr, int64_t cc, uint32_t added, uint32_t color, simd::f32x4 rgb1) {
        const size_t p = size_t(first + rr * W + cc);
        const uint32_t now = coverage[p] | added;
        coverage[p] = uint16_t(now);
        if (log) log->push_back({uint32_t(p), color, added});
        // Multiples of 1/16: alpha is exact and reaches exactly 1 with the last bit.
        CoverageOperator::composite(pixels + 4 * p, rgb1, added, now == kCoverageFull);
        fin[fin_first + rr * fs + cc * fin_col] |= uint8_t(now == kCoverageFull);
    }
};

// FootprintWrites for the bands that have a finished-pixel map and keep no pixel log, nearly
// all: taken once per block, where FootprintWrites is made per fragment (the stores may alias the
// composite's members, so each fragment would load them again), and with neither the log's test
// nor the sink's stride left in the loop. The same stores with the same values.
struct BlockWrites {
    uint16_t* coverage;
    float* pixels;
    uint8_t* fin;
    int64_t W, fs;
    // The n pixels listed (in the words of List, render/fragment_masks_avx2.h) of cell w's
    // footprint gain their sub-samples in colour color.
    template <class List>
    [[gnu::always_inline]] void write(const CellWork& w, const uint32_t* listed, int n, uint32_t color) const {
        const simd::f32x4 rgb1 = unpackColor(color);
        const int64_t first = int64_t(w.fv) * W + w.fu;
        uint16_t* const cov = coverage + first;
        float* const px = pixels + 4 * first;
        uint8_t* const f = fin + int64_t(w.fv) * fs + w.fu;
        for (int i = 0; i < n; ++i) {
            const int64_t rr = List::row(listed[i]), cc = List::col(listed[i]);
            const uint32_t added = List::added(listed[i]);
            const int64_t p = rr * W + cc;
            const uint32_t now = cov[p] | added;
            cov[p] = uint16_t(now);
            CoverageOperator::composite(px + 4 * p, rgb1, added, now == kCoverageFull);
            f[rr * fs + cc] |= uint8_t(now == kCoverageFull);
        }
    }
};

// The pixels a fragment adds sub-samples to, as uniteFragment lists them (added mask above
// the footprint row and column), and the fragment's own mask in each.
struct PixelList {
    const uint32_t *listed, *own;
    int n;
};

// The clip of cell w's footprint in an image W pixels wide and the band's rows band_lo ..
// band_hi - 1 (forFragmentMasks' form), set only when the footprint does not lie inside.
inline void footprintClip(const CellWork& w, int W, int band_lo, int band_hi, int clip[4]) {
    if (!w.inside) clip[0] = -w.fu, clip[1] = W - 1 - w.fu, clip[2] = band_lo - w.fv, clip[3] = band_hi - 1 - w.fv;
}

// A visible cell of the block being drawn: its index in the work list, entry, shape (the
// intensity table's shapes stay in place) and plane offset.
struct DrawnCell {
    int cell;
    uint32_t entry;
    float rho;
    bool back;  // a perspective box's back side (EntryResolver::backSide); else unset
    const FragmentShape* shape;
};

// The coverage composite's drawing with the AVX2 masks (render/fragment_masks_avx2.h), compiled
// for AVX2 with all it inlines; defined after CoverageComposite, whose members it reads.
template <class C>
struct CoverageAvx2;
// The same with the AVX-512 masks (render/fragment_masks_avx512.h).
template <class C>
struct CoverageAvx512;
// CoverageAvx2's plain blocks with real normals' colours eight cells at a time.
template <class C>
struct CoverageColorsAvx2;

template <class T>
class CoverageComposite {
public:
    CoverageComposite(const BandContext& ctx, const T* data)
        : t_(ctx.t), c_(ctx.c), log_(ctx.log), P_(ctx.P), block_(ctx.block),
          along_(ctx.t.perspective ? &ctx.block.d : nullptr), pixels_(ctx.pixels), W_(ctx.W), band_lo_(ctx.band_lo),
          band_hi_(ctx.band_hi), fin_map_(ctx.fin_map),
          magnified_(ctx.t.normals == NormalSource::Central && ctx.t.coverage_view &&
                     magnifiedCells(*ctx.t.coverage_view)),
          kernel_(maskKernel()), entries_(ctx), normals_(ctx.t, data) {}

    // The entries the block's cells read, to refresh before compositeBlock.
    EntryResolver<CoverageOperator>& entries() { return entries_; }

    // Composites the block's count cells of work in traversal order. The entries and plane
    // offsets first, for the whole block: a cell's offset is a chain of three divisions, and
    // cells taken one after the other overlap theirs, which a cell followed by its masks does not;
    // several cells' offsets are one vector computation (render/cpu/pending_plane_offsets.h).
    void compositeBlock(const CellWork* work, int count) {
        // A perspective box's entries are made for the box (EntryResolver::prepareBoxEntries).
        if (t_.perspective) return compositeBoxCells(work, count);
        const CoverageView& view = *t_.coverage_view;
        // The block's shapes are spread over the pool: start their loads together.
        for (int k = 0; k < count; ++k) t_.intensity->prefetchShape(work[k].slot);
        int drawn = 0;
        // Eight offsets a vector where the 16-lane masks run: those CPUs run AVX2.
        PendingPlaneOffsets pending(ISOPLANE_MASKS_AVX2 && kernel_ != MaskKernel::Baseline);
        // A cut frame's back sides show at exposed sub-samples only: asked at the block's first.
        const bool cut_backs = t_.exposed != nullptr;
        int backs_hidden = -1;
        for (int k = 0; k < count; ++k) {
            const CellWork& w = work[k];
            float alpha_total = 0;
            uint32_t e;
            if (!entries_.visibleEntry(w, &e, &alpha_total)) continue;
            const FragmentShape& shape = entries_.shapeOf(w);
            if (cut_backs && shape.back_side) {
                if (backs_hidden < 0) backs_hidden = exposureCovered(t_, work, count, w, P_.K, W_, band_lo_, band_hi_);
                if (backs_hidden) {  // counted as drawn: the same statistics
                    c_.cells_inside += w.own, c_.cells_cut += w.cut && w.own;
                    continue;
                }
            }
            DrawnCell& d = drawn_[size_t(drawn++)];
            d.cell = k, d.entry = e, d.shape = &shape;
            // A kept offset is along the front side's normal; a back side's plane is its negation.
            if (shape.refine || t_.surface_cells) d.rho = shape.back_side ? -w.offset : w.offset;
            else pending.add(shape, w, &d.rho);
        }
        pending.finish();
#if ISOPLANE_MASKS_AVX512
        if (kernel_ == MaskKernel::Avx512) return CoverageAvx512<CoverageComposite>::drawCells(*this, work, drawn);
#endif
#if ISOPLANE_MASKS_AVX2
        if (kernel_ == MaskKernel::Avx2) return CoverageAvx2<CoverageComposite>::drawCells(*this, work, drawn);
#endif
        for (int k = 0; k < drawn; ++k) {
            const DrawnCell& d = drawn_[size_t(k)];
            const CellWork& w = work[d.cell];
            const FragmentShape& shape = *d.shape;
            if (shape.refine) {
                c_.cells_refined += w.own;
                c_.cells_changing += compositeSubcells(w);
                continue;
            }
            drawFragment(w, view, shape, d.rho, d.entry);
        }
    }

private:
    template <class C>
    friend struct CoverageAvx2;
    template <class C>
    friend struct CoverageAvx512;
    template <class C>
    friend struct CoverageColorsAvx2;

    // compositeBlock in a perspective frame, in the box's coverage view (no refinement there).
    // Where the 16-lane masks draw every cell, as compositeBlock: the entries and offsets first
    // (a box's shapes stay until the next box's), then the fragments; else cell by cell.
    void compositeBoxCells(const CellWork* work, int count) {
        entries_.prepareBoxEntries(work, count);
#if ISOPLANE_MASKS_AVX2
        if (kernel_ != MaskKernel::Baseline && !t_.cut && !(t_.normals == NormalSource::Central && block_.magnified))
            return CoverageAvx2<CoverageComposite>::drawBoxCells(*this, work, collectBoxCells(work, count));
#endif
        for (int k = 0; k < count; ++k) {
            const CellWork& w = work[k];
            float alpha_total = 0;
            uint32_t e;
            if (!entries_.visibleEntry(w, &e, &alpha_total)) continue;
            const FragmentShape& shape = entries_.shapeOf(w);
            drawFragment(w, block_.view, shape, boxCellOffset(w, shape, entries_.backSide()), e);
        }
    }
    // A perspective box's cell's plane offset: a kept one is along the front side's normal, a
    // back side's plane its negation (planeOffset is odd in the normal, bit for bit).
    float boxCellOffset(const CellWork& w, const FragmentShape& shape, bool back) const {
        return t_.surface_cells ? (back ? -w.offset : w.offset) : planeOffset(shape, w.value, w.iso);
    }
#if ISOPLANE_MASKS_AVX2
    // The visible cells of a prepared perspective box into drawn_, their offsets eight at once
    // (bit for bit boxCellOffset's); returns how many.
    int collectBoxCells(const CellWork* work, int count) {
        int drawn = 0;
        PendingPlaneOffsets pending(true);
        for (int k = 0; k < count; ++k) {
            const CellWork& w = work[k];
            float alpha_total = 0;
            uint32_t e;
            if (!entries_.visibleEntry(w, &e, &alpha_total)) continue;
            DrawnCell& d = drawn_[size_t(drawn++)];
            d.cell = k, d.entry = e, d.shape = &entries_.shapeOf(w), d.back = entries_.backSide();
            if (t_.surface_cells) d.rho = boxCellOffset(w, *d.shape, d.back);
            else pending.add(*d.shape, w, &d.rho);
        }
        pending.finish();
        return drawn;
    }
#endif

    // Cell w's fragment n.x = rho of entry e, cut when the cell crosses a cut-away.
    [[gnu::always_inline]] void drawFragment(const CellWork& w, const CoverageView& view, const FragmentShape& shape,
                                             float rho, uint32_t e) {
        if (t_.cut) return drawCutFragment(w, view, shape, rho, e);
        auto colorOf = [&] {
            std::array<double, 3> dir;
            const std::array<double, 3>* along = along_ ? perspectiveCellDirection(t_, w, dir) : nullptr;
            return normals_.fragmentColor(w, e, &shape, rho, along, entries_.backSide());
        };
        // A perspective frame's boxes magnify differently; its view is the box's.
        const bool per_pixel = t_.perspective ? t_.normals == NormalSource::Central && block_.magnified : magnified_;
        c_.cells_changing += unite<false>(w, view, shape, rho, colorOf, nullptr, per_pixel);
    }

    // uniteFragment of cell w's fragment; per_pixel: each pixel of a magnified cell's fragment
    // shaded at its own point. Two instances: the common one's loop is the same as without
    // magnified cells.
    template <bool kCut, class ColorOf>
    [[gnu::always_inline]] bool unite(const CellWork& w, const CoverageView& view, const FragmentShape& shape,
                                      float rho, ColorOf& colorOf, const FragmentCut* cut, bool per_pixel) {
        return per_pixel ? uniteMagnified<kCut>(w, view, shape, rho, colorOf, cut)
                         : uniteFragment<kCut>(w, view, shape, rho, w.frac_u, w.frac_v, colorOf, cut);
    }

    // drawFragment in a frame with a cut-away, as planCutFragment plans it. Out of line: the
    // uncut frames' loop stays as it is.
    [[gnu::noinline]] void drawCutFragment(const CellWork& w, const CoverageView& view, const FragmentShape& tuple_shape,
                                           float tuple_rho, uint32_t e) {
        const bool back = tuple_shape.back_side != 0;
        // The colour stays the tuple plane's: the kept cells hold the real normal at that plane.
        auto colorOf = [&] { return normals_.fragmentColor(w, e, &tuple_shape, tuple_rho, nullptr, back); };
        CutFragmentPlan p;
        const CutDraw how = planCutFragment(t_, c_, normals_, P_.K, W_, w, view, tuple_shape, tuple_rho, p);
        if (how == CutDraw::None) return;
        if (how == CutDraw::Plain) {
            c_.cells_changing += unite<false>(w, view, *p.shape, p.rho, colorOf, nullptr, magnified_);
            return;
        }
        // A back side takes its fragment's one colour: the per-pixel normals face the front.
        c_.cells_changing += unite<true>(w, view, *p.shape, p.rho, colorOf, &p.cut, magnified_ && !back);
    }

    // Unites the masks of the fragment n.x = rho (shape, marker position fu, fv) with those of the
    // pixels in the image and the band (a finished pixel is full, so its mask adds nothing); the
    // sub-samples it adds take the packed colour colorOf() returns. In two passes: first, with no
    // branch, the pixels whose mask adds a sub-sample, listed in visiting order; then, only when
    // there are any, the colour and those pixels' writes. Which pixels of a footprint gain a
    // sub-sample follows no pattern a branch predictor learns, and about two in three of the
    // pixels tested gain none. With kCut, only the sub-samples *cut keeps (cutaway.h); without it
    // cut is unused, and the mask loop has no test for it. kPerPixel: a magnified cell's
    // fragment, each pixel shaded at its own point (magnified_shading.h). Returns whether a pixel
    // changed.
    template <bool kCut, bool kPerPixel = false, class ColorOf>
    [[gnu::always_inline]] bool uniteFragment(const CellWork& w, const CoverageView& view, const FragmentShape& shape, float rho, float fu,
                       float fv, ColorOf&& colorOf, const FragmentCut* cut = nullptr) {
        // Most footprints lie inside the image and the band (CellWork::inside), and clip nothing.
        int clip[4];
        footprintClip(w, W_, band_lo_, band_hi_, clip);
        int rect[4];
        // Locals: the pixel stores below may alias anything read through a member. Without a
        // finished-pixel map the finished bytes all go to one byte of the composite's own.
        uint16_t* const coverage = t_.coverage;
        const int64_t W = W_, first = int64_t(w.fv) * W + w.fu;
        // One word a tested pixel, its added sub-samples above its footprint row and column
        // (4 bits each, K <= kMaxFootprint): one store a pixel in the branch-free pass, the
        // image and finished-map positions worked out only for the pixels written.
        static_assert(kMaxFootprint <= 16, "a footprint row and column fit in 4 bits each");
        uint32_t listed[kMaxFootprint * kMaxFootprint];
        uint32_t own[kPerPixel ? kMaxFootprint * kMaxFootprint : 1];
        int n = 0;
        forFragmentMasks(view, shape, rho, P_.K, fu, fv, w.inside ? nullptr : clip, rect, [&](int rr, int cc, uint32_t m) {
            // A back side inside the region (no half-space to test) reads its exposure here:
            // most cut frames' cut fragments are such.
            if constexpr (kCut) m &= cut->count ? cut->mask(rr, cc) : cut->exposed[rr * cut->exposed_stride + cc];
            const uint32_t add = m & ~uint32_t(coverage[first + rr * W + cc]);
            listed[n] = add << 8 | uint32_t(rr << 4 | cc);
            if constexpr (kPerPixel) own[n] = m;
            n += add != 0;
        });
        if (n == 0) return false;
        if constexpr (kPerPixel) {
            writeShadedPixels(w, FragmentPoints(view, shape.normal, rho, fu, fv), PixelList{listed, own, n}, colorOf);
            return true;
        }
        writeListed(w, listed, n, colorOf());
        return true;
    }

    // uniteFragment's second pass: the n listed pixels of cell w's footprint (added sub-samples
    // above the footprint row and column) take color for the sub-samples they gain.
    [[gnu::always_inline]] void writeListed(const CellWork& w, const uint32_t* listed, int n, uint32_t color) {
        const simd::f32x4 rgb1 = unpackColor(color);
        FootprintWrites out = writesOf(w);
        for (int i = 0; i < n; ++i) out.add((listed[i] >> 4) & 15, listed[i] & 15, listed[i] >> 8, color, rgb1);
    }

    // Where the writes to cell w's footprint go.
    [[gnu::always_inline]] FootprintWrites writesOf(const CellWork& w) {
        const int64_t fs = fin_map_ ? int64_t(t_.finished_stride) : 0, fin_col = fin_map_ ? 1 : 0;
        return {t_.coverage, pixels_,  fin_map_ ? fin_map_ : &fin_sink_, int64_t(w.fv) * W_ + w.fu, W_, fs, fin_col,
                int64_t(w.fv) * fs + w.fu * fin_col, log_};
    }

    // uniteFragment of a magnified cell's fragment, out of line: the common case is inlined as
    // it would be without it.
    template <bool kCut, class ColorOf>
    [[gnu::noinline]] bool uniteMagnified(const CellWork& w, const CoverageView& view, const FragmentShape& shape,
                                          float rho, ColorOf& colorOf, const FragmentCut* cut) {
        return uniteFragment<kCut, true>(w, view, shape, rho, w.frac_u, w.frac_v, colorOf, cut);
    }

    // uniteFragment's writes of a magnified cell w's fragment: each pixel's colour that of the
    // real normal at the point of the plane under the fragment's own sub-samples there
    // (colorOf()'s, the fragment's one colour, where that normal is not defined). The fragment's
    // own mask, not what it adds: a pixel's colour must not depend on which fragments covered it
    // first, or a slab composited apart (render/distributed/) would differ from the whole render.
    template <class ColorOf>
    void writeShadedPixels(const CellWork& w, const FragmentPoints& points, const PixelList& list, ColorOf&& colorOf) {
        std::array<double, 3> dir;
        const std::array<double, 3>* along = along_ ? perspectiveCellDirection(t_, w, dir) : nullptr;
        const bool back = entries_.backSide();
        uint32_t fragment_color = 0;
        bool have_fragment_color = false;
        CellShadingSamples samples;
        normals_.shadingSamples(w, &samples);
        FragmentRays rays;
        for (int i = 0; i < list.n; ++i)
            rays.add(points, int(list.listed[i]) & 15, int(list.listed[i] >> 4) & 15, list.own[i]);
        rays.pad();
        uint32_t colors[FragmentRays::kMost];
        uint8_t shaded[FragmentRays::kMost];
        normals_.pointColors(samples, w, rays, points.e, along, back, colors, shaded);
        FootprintWrites out = writesOf(w);
        for (int i = 0; i < list.n; ++i) {
            uint32_t color = colors[i];
            if (!shaded[i]) {
                if (!have_fragment_color) fragment_color = colorOf(), have_fragment_color = true;
                color = fragment_color;
            }
            out.add((list.listed[i] >> 4) & 15, list.listed[i] & 15, list.listed[i] >> 8, color, unpackColor(color));
        }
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
            changed |= uniteFragment<false>(w, view, f.shape, f.rho, w.frac_u + shift[0], w.frac_v + shift[1],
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
    const bool magnified_;  // central normals and an orthographic view whose cells are magnified
    const MaskKernel kernel_;  // the masks' kernel (render/mask_kernel.h)
    std::array<DrawnCell, kWorkCells> drawn_;
    // Where the finished bytes of a band without a finished-pixel map go.
    uint8_t fin_sink_ = 0;
    // Owned rather than referred to: one load less per cell on the hot path.
    EntryResolver<CoverageOperator> entries_;
    const RealNormals<T> normals_;
};

template <class T>
struct CompositeStep<CoverageOperator, T> {
    using type = CoverageComposite<T>;
};


}  // namespace isoplane

// CoverageAvx2, CoverageAvx512 and CoverageColorsAvx2, which read CoverageComposite's members.
#include "render/cpu/composite_coverage_avx2.h"
#include "render/cpu/composite_coverage_avx512.h"
#include "render/cpu/composite_coverage_colors_avx2.h"

// SPDX-License-Identifier: BSD-3-Clause
// The 'over' composite step (render/ops/over.h): translucent layers of isosurfaces, each visible
// cell's fragment the polygon where its plane crosses the dilated cell (as in the coverage step),
// composited per 4 x 4 sub-sample front to back. Each pixel keeps, per layer, the mask of the
// sub-samples that layer has covered (Traversal::coverage, layer_count masks a pixel): a sub-sample
// s's transmittance is the product of (1 - opacity) over the layers that covered it, all in front
// of the fragment being drawn, since fragments arrive in visibility order. A fragment of layer L
// adds to a pixel, for the sub-samples it covers that L had not covered yet, the weight
// sum_s T_s * opacity_L / 16 times its colour (premultiplied 'over' per sub-sample, averaged over
// the pixel's 16); a sub-sample L covered already (the neighbouring cell's dilated polygon, or a
// second crossing of the same layer) takes nothing more. A pixel is opaque, alpha set to exactly 1
// and finished for occlusion culling, once the opaque layers' masks together cover all 16.
// docs/design/compositing.md gives the reasons and the error bound. Internal to the renderer.
#pragma once

#include <array>
#include <cstdint>

#include "common/simd.h"
#include "render/composite.h"
#include "render/cpu/entries.h"
#include "render/cpu/magnified_shading.h"
#include "render/cpu/real_normals.h"
#include "render/fragment_masks.h"
#include "render/ops/over.h"

namespace isoplane {

template <class T>
class OverComposite {
public:
    OverComposite(const BandContext& ctx, const T* data)
        : t_(ctx.t), c_(ctx.c), log_(ctx.log), P_(ctx.P), pixels_(ctx.pixels), W_(ctx.W), band_lo_(ctx.band_lo),
          band_hi_(ctx.band_hi), fin_map_(ctx.fin_map), layer_(ctx.t.layer_index), layers_(ctx.t.layer_count),
          opaque_layers_(ctx.t.opaque_layers),
          magnified_(ctx.t.normals == NormalSource::Central && magnifiedCells(*ctx.t.coverage_view)),
          entries_(ctx), normals_(ctx.t, data) {
        for (int L = 0; L < kMaxSurfaceLayers; ++L)
            clear_[size_t(L)] = L < layers_ && t_.layer_opacity ? 1.0f - t_.layer_opacity[L] : 0.0f;
        opacity_ = t_.layer_opacity ? t_.layer_opacity[layer_] : 1.0f;
    }

    // The entries the block's cells read, to refresh before compositeBlock.
    EntryResolver<OverOperator>& entries() { return entries_; }

    // Composites the block's count cells of work in traversal order.
    void compositeBlock(const CellWork* work, int count) {
        for (int k = 0; k < count; ++k) t_.intensity->prefetchShape(work[k].slot);
        for (int k = 0; k < count; ++k) compositeCell(work[k]);
    }

    // Composites one cell of this traversal's layer: its fragment's sub-samples not yet covered by
    // the layer take its colour, weighted by their transmittance. A magnified cell's pixels are
    // shaded each at its own point (magnified_shading.h), as the coverage step shades them.
    void compositeCell(const CellWork& w) {
        float alpha_total = 0;
        uint32_t e;
        if (!entries_.visibleEntry(w, &e, &alpha_total)) return;
        const FragmentShape& shape = t_.intensity->shape(w.slot);
        const float rho = t_.surface_cells ? w.offset : planeOffset(shape, w.value, w.iso);
        const int clip[4] = {-w.fu, W_ - 1 - w.fu, band_lo_ - w.fv, band_hi_ - 1 - w.fv};
        int rect[4];
        bool have_color = false, changed = false;
        uint32_t color = 0;
        simd::f32x4 rgb1 = simd::f32x4::splat(0.0f);
        FragmentPoints points;
        if (magnified_) points = FragmentPoints(*t_.coverage_view, shape.normal, rho, w.frac_u, w.frac_v);
        forFragmentMasks(*t_.coverage_view, shape, rho, P_.K, w.frac_u, w.frac_v, clip, rect,
                         [&](int rr, int cc, uint32_t m) {
                             const size_t p = size_t(w.fv + rr) * size_t(W_) + size_t(w.fu + cc);
                             uint16_t* masks = t_.coverage + p * size_t(layers_);
                             const uint32_t added = m & ~uint32_t(masks[layer_]);
                             if (!added) return;
                             if (!have_color) {
                                 color = normals_.fragmentColor(w, e, &shape, rho);
                                 rgb1 = unpackColor(color);
                                 have_color = true;
                             }
                             masks[layer_] = uint16_t(masks[layer_] | added);
                             changed = true;
                             uint32_t pixel_color;
                             if (magnified_ && pointColor(w, points, rr, cc, m, &pixel_color))
                                 compositePixel(p, w.fu + cc, w.fv + rr, masks, added, pixel_color,
                                                unpackColor(pixel_color));
                             else compositePixel(p, w.fu + cc, w.fv + rr, masks, added, color, rgb1);
                         });
        c_.cells_changing += changed;
    }

private:
    // The colour of footprint pixel (cc, rr) at the surface under the fragment's sub-samples
    // covers there (the fragment's own, not those it adds: as in the coverage step).
    bool pointColor(const CellWork& w, const FragmentPoints& points, int rr, int cc, uint32_t covers,
                    uint32_t* color) const {
        float cu, cv, x[3];
        maskCentroid(covers, &cu, &cv);
        points.at(cc, rr, cu, cv, x);
        return normals_.pointColor(w, x, points.e, nullptr, false, color);
    }

    // Pixel p = (col, row), whose layer masks (this layer's already holding added) are masks.
    void compositePixel(size_t p, int col, int row, const uint16_t* masks, uint32_t added, uint32_t color,
                        simd::f32x4 rgb1) {
        const float weight = transmittance(masks, added) * (opacity_ * (1.0f / 16.0f));
        uint32_t opaque = 0;
        for (int L = 0; L < layers_; ++L) opaque |= (opaque_layers_ >> L & 1u) ? uint32_t(masks[L]) : 0u;
        const bool full = opaque == kCoverageFull;
        if (log_) log_->push_back({uint32_t(p), color, OverOperator::amount(weight, full)});
        OverOperator::composite(pixels_ + 4 * p, rgb1, weight, full);
        if (full && fin_map_) fin_map_[size_t(row) * t_.finished_stride + size_t(col)] = 1;
    }

    // The sum over the sub-samples of added of their transmittance in front of this layer: the
    // product of (1 - opacity) of the other layers that covered each.
    float transmittance(const uint16_t* masks, uint32_t added) const {
        if (layers_ == 1) return float(simd::popcount(added));
        float sum = 0;
        for (uint32_t bits = added; bits; bits &= bits - 1) {
            const int s = __builtin_ctz(bits);
            float through = 1.0f;
            for (int L = 0; L < layers_; ++L)
                if (L != layer_ && (masks[L] >> s & 1u)) through *= clear_[size_t(L)];
            sum += through;
        }
        return sum;
    }

    Traversal& t_;
    BandCounters& c_;
    std::vector<PixelEvent>* const log_;
    const CellProjection& P_;
    float* const pixels_;
    const int W_, band_lo_, band_hi_;
    uint8_t* const fin_map_;
    const int layer_, layers_;
    const uint32_t opaque_layers_;
    std::array<float, kMaxSurfaceLayers> clear_{};  // 1 - each layer's opacity
    float opacity_ = 1.0f;
    const bool magnified_;  // central normals and a view whose cells are magnified
    // Owned rather than referred to: one load less per cell on the hot path.
    EntryResolver<OverOperator> entries_;
    const RealNormals<T> normals_;
};

template <class T>
struct CompositeStep<OverOperator, T> {
    using type = OverComposite<T>;
};

}  // namespace isoplane

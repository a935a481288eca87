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

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>

#include "common/simd.h"
#include "render/composite.h"
#include "render/cpu/entries.h"
#include "render/cpu/magnified_shading.h"
#include "render/cpu/real_normals.h"
#include "render/cpu/second_sheets.h"
#include "render/cpu/second_sheets_avx2.h"
#include "render/fragment_masks.h"
#include "render/fragment_masks_avx2.h"
#include "render/mask_kernel.h"
#include "render/ops/over.h"

namespace isoplane {

namespace over_detail {
// bits (bit L: layer L) as the bits of the layers' first mask slots, sheets slots a layer.
inline uint32_t slotBits(uint32_t bits, int sheets) {
    uint32_t slots = 0;
    for (int L = 0; L < kMaxSurfaceLayers; ++L) slots |= (bits >> L & 1u) << (L * sheets);
    return slots;
}
// How much deeper than a fragment of the layer's first sheet at a pixel a fragment must lie to
// be a second sheet: kSheetGapCells times the depth a cell spans (neighbouring cells of one
// sheet, whose dilated polygons overlap, lie within one of each other), plus the depth the
// first fragment's plane spans over kGrazingPixels pixels (at a grazing angle, one sheet's
// cells covering different sub-samples of a pixel lie far apart along the view). Where rays
// are tested (keepRealSecondSheets: grazing overlaps rejected), kTestedSheetGapCells alone.
constexpr double kSheetGapCells = 2.0;
constexpr double kGrazingPixels = 2.0;
constexpr double kTestedSheetGapCells = 1.25;
// The opacity up to which a layer's magnified pixels are shaded where their rays meet the
// fragment's plane (PixelPoint::Plane) rather than at their first crossing: on headsq's skin at
// 0.3 the search was half the layer's per-pixel shading and moved its images' PSNR against the
// reference by 0.05 dB; an opaque layer's thin bone needs it (2 dB).
constexpr float kPlanePointOpacity = 0.5f;
}  // namespace over_detail

// The pixels of a fragment whose masks add sub-samples (OverComposite::compositeCell's first
// pass), in visiting order: the pixel's index, the sub-samples it adds to the layer's first and
// second sheets, and the fragment's own mask there.
struct AddedPixels {
    static constexpr int kMost = 16 * 16;  // the most pixels of a footprint (planView's limit)
    uint32_t pixel[kMost], added[kMost], again[kMost], own[kMost];
};

// The first pass's visit of footprint pixel (rr, cc), mask m, for a layer without second sheets:
// listed when m adds sub-samples the layer had not covered and the pixel is not finished. A
// finished pixel takes nothing and keeps its masks, so that the masks the resolve reads are the
// same whether occlusion culling skipped the cell or not. Without a branch on the mask.
struct FirstSheetVisit {
    const float* image;
    const uint16_t* coverage;
    size_t layers, layer;  // mask slots per pixel, and the layer's first
    int64_t first, W;      // the footprint's first pixel, the image's width
    AddedPixels* out;
    int n = 0;
    [[gnu::always_inline]] void operator()(int rr, int cc, uint32_t m) {
        const int64_t p = first + rr * W + cc;
        const uint32_t open = OverOperator::finished(image + 4 * p) ? 0u : m;
        const uint32_t add = open & ~uint32_t(coverage[size_t(p) * layers + layer]);
        out->pixel[n] = uint32_t(p), out->added[n] = add, out->again[n] = 0, out->own[n] = m;
        n += add != 0;
    }
};

// The same visit for a layer with second sheets: a fragment lying deeper than the farthest reach
// of the layer's first sheet at the pixel (depths) takes the sub-samples the first sheet covered
// for the second; depth and reach: the fragment's depth and how far behind it its sheet reaches.
struct SecondSheetVisit {
    const float* image;
    const uint16_t* coverage;
    float* depths;
    size_t layers, layer;
    int64_t first, W;
    float depth, reach;
    bool rays_tested;  // the second sheets' rays are tested (keepRealSecondSheets)
    AddedPixels* out;
    int n = 0;
    [[gnu::always_inline]] void operator()(int rr, int cc, uint32_t m) {
        const int64_t p = first + rr * W + cc;
        if (!m || OverOperator::finished(image + 4 * p)) return;
        const uint16_t* masks = coverage + size_t(p) * layers + layer;
        const uint32_t had = masks[0];
        uint32_t add2 = 0;
        float& farthest = depths[p];
        if (!had) farthest = reach;
        else if (depth > farthest) {
            add2 = m & had & ~uint32_t(masks[1]);
            if (rays_tested && !add2) farthest = reach;  // wholly a first sheet here
        }
        else farthest = std::max(farthest, reach);
        out->pixel[n] = uint32_t(p), out->added[n] = m & ~had, out->again[n] = add2, out->own[n] = m;
        n += (out->added[n] | add2) != 0;
    }
};

// The pixels visit lists of cell w's fragment (shape, plane offset rho, K x K footprint, clipped
// to clip), with the x86-64-v2 masks; returns how many. The visitor is copied into a local, so
// that its fields stay in registers across the list's stores.
template <class Visit>
[[gnu::always_inline]] inline int listFragmentPixels(const CoverageView& view, const FragmentShape& shape, float rho,
                                                     int K, const CellWork& w, const int clip[4], Visit visit) {
    int rect[4];
    forFragmentMasks(view, shape, rho, K, w.frac_u, w.frac_v, clip, rect, visit);
    return visit.n;
}

// listFragmentPixels with the AVX2 masks (render/fragment_masks_avx2.h), the same bits: compiled
// for AVX2 with the visit it inlines, reached only where maskKernel() is MaskKernel::Avx2.
struct OverAvx2 {
#if ISOPLANE_MASKS_AVX2
    template <class Visit>
    [[gnu::target("avx2"), gnu::noinline]] static int listPixels(const CoverageView& view, const FragmentShape& shape,
                                                                 float rho, int K, const CellWork& w, const int clip[4],
                                                                 Visit visit) {
        int rect[4];
        forFragmentMasksAvx2(FragmentViewConstants(view), shape, rho, K, w.frac_u, w.frac_v, clip, rect, visit);
        return visit.n;
    }
#else
    template <class Visit>
    static int listPixels(const CoverageView& view, const FragmentShape& shape, float rho, int K, const CellWork& w,
                          const int clip[4], Visit visit) {
        return listFragmentPixels(view, shape, rho, K, w, clip, visit);
    }
#endif
};

// The transmittance in front of a mask slot of the sub-samples a fragment adds: per sub-sample
// the product of (1 - opacity) over the other slots that covered it, summed over the sub-samples.
// For up to kThroughLayers slots read from tables of the products over the sets of slots in
// front, in the order and with the rounding of the per-sub-sample loop.
class SlotTransmittance {
public:
    // layers: mask slots a pixel, sheets of them a layer; opacity: each layer's (nullptr: all 1).
    SlotTransmittance(int layers, int sheets, const float* opacity) : layers_(layers) {
        for (int L = 0; L < kMaxMaskSlots; ++L)
            clear_[size_t(L)] = L < layers_ && opacity ? 1.0f - opacity[L / sheets] : 0.0f;
        if (layers_ <= kThroughLayers) fill();
    }

    // The sum over the sub-samples of added, in ascending order, of their transmittance in front
    // of mask slot `slot`: the product of (1 - opacity) of the other slots that covered each.
    float sum(const uint16_t* masks, uint32_t added, int slot) const {
        if (layers_ == 1) return float(simd::popcount(added));
        if (layers_ > kThroughLayers) return byProduct(masks, added, slot);
        // Most pixels lie wholly in front of, or wholly behind, each other layer: every sub-sample
        // of added then has the same layers in front, and the sum is read from the table.
        uint32_t front = 0, mixed = 0;
        for (int L = 0; L < layers_; ++L) {
            const uint32_t covered = uint32_t(masks[L]) & added;
            front |= uint32_t(covered == added && L != slot) << L;
            mixed |= uint32_t(covered != 0 && covered != added && L != slot);
        }
        if (!mixed) return uniform_[front][size_t(simd::popcount(added))];
        float total = 0;
        for (uint32_t bits = added; bits; bits &= bits - 1) {
            const int s = __builtin_ctz(bits);
            uint32_t set = 0;
            for (int L = 0; L < layers_; ++L) set |= (uint32_t(masks[L]) >> s & 1u) << L;
            total += through_[set & ~(1u << slot)];
        }
        return total;
    }

    // sum() of a pixel of four mask slots (two layers with second sheets, the common
    // layered scene), whose masks are also the 16-bit lanes of lanes (slot L in bits 16 L ..):
    // the slots' tests against added at once (render/ops/over.h's mask_lanes).
    float sum4(uint64_t lanes, const uint16_t* masks, uint32_t added, int slot) const {
        using mask_lanes::nonzero;
        const uint64_t spread = uint64_t(added) * 0x0001000100010001ull, covered = lanes & spread;
        const uint32_t others = 0xfu & ~(1u << slot);
        const uint32_t partly = nonzero(covered ^ spread);  // slots not covering all of added
        if (nonzero(covered) & partly & others) return sum(masks, added, slot);
        return uniform_[~partly & others][size_t(simd::popcount(added))];
    }

private:
    // Layers up to which the transmittance of a sub-sample is read from a table of the products
    // over the sets of layers in front (2^layers floats); beyond it, multiplied out per sub-sample.
    static constexpr int kThroughLayers = 8;

    // through_[set] for every set of mask slots (bits): the product of (1 - opacity) over the set
    // in ascending order, the order byProduct multiplies in, so that both give the
    // same float; and uniform_[set][k], the sum of k of them added one by one, as the
    // per-sub-sample loop adds them. Read for sets without the slot being drawn.
    void fill() {
        for (uint32_t set = 0; set < (1u << layers_); ++set) {
            float through = 1.0f;
            for (int L = 0; L < layers_; ++L)
                if (set >> L & 1u) through *= clear_[size_t(L)];
            through_[set] = through;
            float running = 0;
            uniform_[set][0] = 0;
            for (int k = 1; k <= 16; ++k) uniform_[set][size_t(k)] = running += through;
        }
    }

    // sum() multiplied out per sub-sample: more layers than the tables are made for.
    float byProduct(const uint16_t* masks, uint32_t added, int slot) const {
        float total = 0;
        for (uint32_t bits = added; bits; bits &= bits - 1) {
            const int s = __builtin_ctz(bits);
            float through = 1.0f;
            for (int L = 0; L < layers_; ++L)
                if (L != slot && (masks[L] >> s & 1u)) through *= clear_[size_t(L)];
            total += through;
        }
        return total;
    }

    const int layers_;
    std::array<float, kMaxMaskSlots> clear_{};  // 1 - each slot's layer's opacity
    std::array<float, 1u << kThroughLayers> through_{};
    std::array<std::array<float, 17>, 1u << kThroughLayers> uniform_;  // filled up to 2^layers_ sets
};

template <class T>
class OverComposite {
public:
    OverComposite(const BandContext& ctx, const T* data)
        : t_(ctx.t), c_(ctx.c), log_(ctx.log), P_(ctx.P), pixels_(ctx.pixels), W_(ctx.W), band_lo_(ctx.band_lo),
          band_hi_(ctx.band_hi), fin_map_(ctx.fin_map), sheets_(ctx.t.layer_depths ? 2 : 1),
          layer_(ctx.t.layer_index * sheets_), layers_(ctx.t.layer_count * sheets_),
          opaque_layers_(over_detail::slotBits(ctx.t.opaque_layers, sheets_)),
          transmittance_(layers_, sheets_, ctx.t.layer_opacity), colors_(ctx.t.layer_colors),
          depths_(ctx.t.layer_depths), plane_(size_t(ctx.t.width) * size_t(ctx.t.height)),
          magnified_(ctx.t.normals == NormalSource::Central && magnifiedCells(*ctx.t.coverage_view)),
          avx2_(maskKernel() == MaskKernel::Avx2),
          entries_(ctx), normals_(ctx.t, data) {
        opacity_ = t_.layer_opacity ? t_.layer_opacity[t_.layer_index] : 1.0f;
        second_ = depths_ != nullptr && opacity_ < 1.0f;
        rays_tested_ = second_ && normals_.shadesPoints();
        pixel_point_ = opacity_ <= over_detail::kPlanePointOpacity ? PixelPoint::Plane : PixelPoint::FirstCrossing;
        double step = 0;
        for (int k = 0; k < 3; ++k) {
            depth_step_[size_t(k)] = float(t_.d[size_t(k)] / t_.inv_spacing[size_t(k)]);
            step += std::fabs(double(depth_step_[size_t(k)]));
        }
        using over_detail::kSheetGapCells, over_detail::kTestedSheetGapCells;
        sheet_gap_ = float((rays_tested_ ? kTestedSheetGapCells : kSheetGapCells) * step);
        double pixel = 0;
        for (int k = 0; k < 3; ++k) pixel += std::pow(t_.coverage_view->a[size_t(k)] / t_.inv_spacing[size_t(k)], 2);
        pixel_depth_ = rays_tested_ ? 0.0f : float(over_detail::kGrazingPixels * std::sqrt(pixel));
        opaque_lanes_ = mask_lanes::spread(opaque_layers_ & 0xfu);
    }

    // The entries the block's cells read, to refresh before prepareBlock.
    EntryResolver<OverOperator>& entries() { return entries_; }

    // Composites the block's count cells of work in traversal order.
    void compositeBlock(const CellWork* work, int count) {
        prepareBlock(work, count);
        for (int k = 0; k < count; ++k) compositeCell(k);
    }

    // The entries and plane offsets of the block's count cells of work (refreshed), before their
    // fragments: computed for the whole block first, the offsets' chains of divisions are
    // independent and overlap. work must stay unchanged until the block's cells are composited.
    void prepareBlock(const CellWork* work, int count) {
        work_ = work;
        for (int k = 0; k < count; ++k) t_.intensity->prefetchShape(work[k].slot);
        const bool kept = t_.surface_cells != nullptr;
        for (int k = 0; k < count; ++k) {
            const CellWork& w = work[k];
            Drawn& d = drawn_[size_t(k)];
            float alpha_total = 0;
            d.visible = entries_.visibleEntry(w, &d.entry, &alpha_total);
            if (d.visible) d.rho = kept ? w.offset : planeOffset(t_.intensity->shape(w.slot), w.value, w.iso);
        }
    }

    // Composites cell k of the prepared block: its fragment's sub-samples not yet covered by this
    // traversal's layer take its colour, weighted by their transmittance. In two passes, as the
    // coverage step's (composite_coverage.h): first, without a branch, the pixels whose mask adds a
    // sub-sample; then, only when there are any, the colour and those pixels' writes.
    void compositeCell(int k) {
        const Drawn& d = drawn_[size_t(k)];
        if (!d.visible) return;
        const CellWork& w = work_[k];
        const FragmentShape& shape = t_.intensity->shape(w.slot);
        const int clip[4] = {-w.fu, W_ - 1 - w.fu, band_lo_ - w.fv, band_hi_ - 1 - w.fv};
        // Locals: the pixel stores below may alias anything read through a member.
        uint16_t* const coverage = t_.coverage;
        const size_t layers = size_t(layers_), layer = size_t(layer_);
        const int64_t W = W_, first = int64_t(w.fv) * W + w.fu;
        AddedPixels listed;
        uint32_t* const pixel = listed.pixel;
        uint32_t* const added = listed.added;
        uint32_t* const again = listed.again;
        uint32_t* const own = listed.own;
        int n = 0;
        if (second_) {
            const float depth = cellDepth(w);
            SecondSheetVisit visit{pixels_, coverage, depths_, layers, layer, first, W, depth,
                                   depth + sheetSlack(shape), rays_tested_, &listed};
            n = avx2_ ? OverAvx2::listPixels(*t_.coverage_view, shape, d.rho, P_.K, w, clip, visit)
                      : listFragmentPixels(*t_.coverage_view, shape, d.rho, P_.K, w, clip, visit);
        } else {
            FirstSheetVisit visit{pixels_, coverage, layers, layer, first, W, &listed};
            n = avx2_ ? OverAvx2::listPixels(*t_.coverage_view, shape, d.rho, P_.K, w, clip, visit)
                      : listFragmentPixels(*t_.coverage_view, shape, d.rho, P_.K, w, clip, visit);
        }
        if (rays_tested_ && n > 0) n = keepRealSecondSheets(w, shape, d.rho, pixel, added, again, own, n);
        if (n == 0) return;
        uint32_t pixel_color[kFootprintPixels];
        uint8_t shaded[kFootprintPixels];
        // A magnified fragment's own colour only where a pixel's normal is not defined.
        const bool all_shaded = magnified_ && shadePixels(w, shape, d.rho, pixel, own, n, pixel_color, shaded) == n;
        const uint32_t color = all_shaded ? 0 : normals_.fragmentColor(w, d.entry, &shape, d.rho);
        const simd::f32x4 rgb1 = unpackColor(color);
        for (int i = 0; i < n; ++i) {
            uint16_t* masks = coverage + size_t(pixel[i]) * layers;
            masks[layer] = uint16_t(masks[layer] | added[i]);
            if (again[i]) masks[layer + 1] = uint16_t(masks[layer + 1] | again[i]);
            const bool own_color = magnified_ && shaded[i];
            const uint32_t pixel_color_i = own_color ? pixel_color[i] : color;
            const simd::f32x4 pixel_rgb1 = own_color ? unpackColor(pixel_color[i]) : rgb1;
            if (added[i]) compositePixel(pixel[i], masks, added[i], layer_, pixel_color_i, pixel_rgb1);
            if (again[i]) compositePixel(pixel[i], masks, again[i], layer_ + 1, pixel_color_i, pixel_rgb1);
        }
        c_.cells_changing += 1;
    }

private:
    // The colours of magnified cell w's fragment (shape, plane offset rho) at image pixels
    // pixel[0..n), each at its point under the sub-samples own[i] there (RealNormals::pointColors):
    // the fragment's own mask, not what it adds, so that a pixel's colour does not depend on which
    // fragments covered it first (a slab composited apart gets the same colour). Returns how many
    // were shaded.
    [[gnu::noinline]] int shadePixels(const CellWork& w, const FragmentShape& shape, float rho, const uint32_t* pixel,
                                       const uint32_t* own, int n, uint32_t* color, uint8_t* shaded) const {
        const FragmentPoints points(*t_.coverage_view, shape.normal, rho, w.frac_u, w.frac_v);
        CellShadingSamples samples;
        normals_.shadingSamples(w, &samples);
        FragmentRays rays;
#if ISOPLANE_MASKS_AVX2
        if (avx2_) addImagePixels8(rays, points, pixel, own, n, W_, w.fu, w.fv);
        else addImagePixels(rays, points, pixel, own, n, w);
#else
        addImagePixels(rays, points, pixel, own, n, w);
#endif
        return normals_.pointColors(samples, w, rays, points.e, nullptr, false, color, shaded, pixel_point_);
    }

    // The rays of cell w's fragment (plane points points) under image pixels pixel[0..n), each
    // under its own mask own[i], added to rays and padded.
    void addImagePixels(FragmentRays& rays, const FragmentPoints& points, const uint32_t* pixel, const uint32_t* own,
                        int n, const CellWork& w) const {
        // A pixel's row without an integer division: its index is row W + col with 0 <= col < W,
        // so (index + 1/2) / W lies at least 1 / (2 W) clear of an integer, far beyond the double's
        // rounding for any image the renderer draws.
        const double inv_width = 1.0 / double(W_);
        for (int i = 0; i < n; ++i) {
            const int row = int((double(pixel[i]) + 0.5) * inv_width), col = int(pixel[i]) - row * W_;
            rays.add(points, col - w.fu, row - w.fv, own[i]);
        }
        rays.pad();
    }

    // Keeps, of the sub-samples again[i] that pixels pixel[0..n) of cell w's fragment took for a
    // second sheet, those whose rays enter the layer in this cell (second_sheets.h), and drops
    // the pixels left with nothing to add. Returns how many stay.
    [[gnu::noinline]] int keepRealSecondSheets(const CellWork& w, const FragmentShape& shape, float rho, uint32_t* pixel,
                                               uint32_t* added, uint32_t* again, uint32_t* own, int n) const {
        int cc[kFootprintPixels], rr[kFootprintPixels], at[kFootprintPixels], m = 0;
        uint32_t bits[kFootprintPixels];
        for (int i = 0; i < n; ++i)
            if (again[i]) {
                rr[m] = int(pixel[i] / uint32_t(W_)) - w.fv, cc[m] = int(pixel[i] % uint32_t(W_)) - w.fu;
                at[m] = i, bits[m++] = again[i];
            }
        if (m == 0) return n;
        float v[8], iso = 0;
        normals_.cellValues(w, v, &iso);
        const FragmentPoints points(*t_.coverage_view, shape.normal, rho, w.frac_u, w.frac_v);
#if ISOPLANE_MASKS_AVX2
        if (avx2_) keepSubSamplesEnteringCellAvx2(v, iso, points, cc, rr, bits, m);
        else keepSubSamplesEnteringCell(v, iso, points, cc, rr, bits, m);
#else
        keepSubSamplesEnteringCell(v, iso, points, cc, rr, bits, m);
#endif
        for (int j = 0; j < m; ++j) again[at[j]] = bits[j];
        int kept = 0;
        for (int i = 0; i < n; ++i)
            if (added[i] | again[i]) pixel[kept] = pixel[i], added[kept] = added[i], again[kept] = again[i], own[kept++] = own[i];
        return kept;
    }

    // The depth along the view of cell w's lowest corner.
    float cellDepth(const CellWork& w) const {
        return float(w.x) * depth_step_[0] + float(w.y) * depth_step_[1] + float(w.z) * depth_step_[2];
    }
    // The slack of the second-sheet rule (over_detail::kSheetGapCells) for a fragment's shape.
    float sheetSlack(const FragmentShape& shape) const {
        float nd = 0, nn = 0;
        for (int k = 0; k < 3; ++k) {
            const float n = shape.normal[k] * float(t_.inv_spacing[size_t(k)]);  // the world gradient
            nd += n * float(t_.d[size_t(k)]), nn += n * n;
        }
        const float c = std::max(std::fabs(nd) / std::sqrt(std::max(nn, 1e-30f)), 0.05f);
        return sheet_gap_ + pixel_depth_ * std::sqrt(std::max(1.0f - c * c, 0.0f)) / c;
    }

    // The most pixels of a footprint (planView refuses footprints over 16 x 16).
    static constexpr int kFootprintPixels = 16 * 16;

    // Pixel p, whose layer masks (mask slot's already holding added) are masks.
    void compositePixel(size_t p, const uint16_t* masks, uint32_t added, int slot, uint32_t color, simd::f32x4 rgb1) {
        float through;
        bool full;
        if (layers_ == 4) {
            const uint64_t lanes = mask_lanes::load(masks);
            through = transmittance_.sum4(lanes, masks, added, slot);
            uint64_t opaque = lanes & opaque_lanes_;
            opaque |= opaque >> 32;
            opaque |= opaque >> 16;
            full = (opaque & 0xffffu) == kCoverageFull;
        } else {
            through = transmittance_.sum(masks, added, slot);
            uint32_t opaque = 0;
            for (int L = 0; L < layers_; ++L) opaque |= uint32_t(masks[L]) & (0u - (opaque_layers_ >> L & 1u));
            full = opaque == kCoverageFull;
        }
        const float weight = through * (opacity_ * (1.0f / 16.0f));
        if (log_) log_->push_back({uint32_t(p), color, OverOperator::amount(weight, full)});
        if (colors_) colors_[size_t(slot - layer_) * plane_ + p] = color;
        OverOperator::composite(pixels_ + 4 * p, rgb1, weight, full);
        if (full && fin_map_) {
            const size_t row = p / size_t(W_), col = p - row * size_t(W_);
            fin_map_[row * t_.finished_stride + col] = 1;
        }
    }

    Traversal& t_;
    BandCounters& c_;
    std::vector<PixelEvent>* const log_;
    const CellProjection& P_;
    float* const pixels_;
    const int W_, band_lo_, band_hi_;
    uint8_t* const fin_map_;
    const int sheets_;          // mask slots per layer: 2 with second sheets (layer_depths), else 1
    const int layer_, layers_;  // this layer's first mask slot, and the slots per pixel
    const uint32_t opaque_layers_;  // the opaque layers' first slots
    uint64_t opaque_lanes_ = 0;     // with four slots: 0xffff in the opaque slots' 16-bit lanes
    const SlotTransmittance transmittance_;
    uint32_t* const colors_;  // per slot of the layer, its last colour per pixel, for the resolve
    float* const depths_;     // Traversal::layer_depths
    const size_t plane_;      // pixels of the image: the colour planes' size
    bool second_ = false;     // this layer draws second sheets
    bool rays_tested_ = false;  // and tests their sub-samples' rays (central normals read the samples)
    PixelPoint pixel_point_ = PixelPoint::FirstCrossing;  // where a magnified pixel is shaded
    std::array<float, 3> depth_step_{};  // a cell's depth along the view per cell index step
    float sheet_gap_ = 0;
    float pixel_depth_ = 0;  // kGrazingPixels pixels, world units
    float opacity_ = 1.0f;
    const bool magnified_;  // central normals and a view whose cells are magnified
    const bool avx2_;       // the masks' kernel is AVX2's (render/mask_kernel.h)
    // The prepared block: its cells, and per cell its entry and plane offset.
    struct Drawn {
        bool visible;
        uint32_t entry;
        float rho;
    };
    const CellWork* work_ = nullptr;
    std::array<Drawn, kWorkCells> drawn_;
    // Owned rather than referred to: one load less per cell on the hot path.
    EntryResolver<OverOperator> entries_;
    const RealNormals<T> normals_;
};

template <class T>
struct CompositeStep<OverOperator, T> {
    using type = OverComposite<T>;
};

}  // namespace isoplane

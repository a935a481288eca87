// SPDX-License-Identifier: BSD-3-Clause
// The 'add' composite step (paper section 4.4): each visible cell's projected area spread over its
// footprint by the cell projection table (section 4.3), each share composited front to back with
// the 'add' operator (composite.h), the block's cells in traversal order. A footprint inside the
// image and the band is drawn without per-pixel tests, the usual 3 x 3 one unrolled; the
// finished-pixel map (the band loop's occlusion tests) is kept as pixels reach alpha = 1.
// Internal to the renderer.
#pragma once

#include <algorithm>
#include <cstdint>

#include "common/simd.h"
#include "render/composite.h"
#include "render/cpu/entries.h"
#include "render/cpu/real_normals.h"
#include "render/ops/add.h"

namespace isoplane {

// Composites one fragment over a K x K footprint that lies inside the band (kK: K known at compile
// time, else 0 and k given); with kTrack, records in fin (the finished-pixel map at the
// footprint's first pixel) which pixels are finished afterwards.
template <int kK, bool kTrack>
inline void compositeFootprint(float* line, size_t stride, const float* frac, simd::f32x4 rgb1, float alpha, uint8_t* fin,
                               size_t fin_stride, int k = kK) {
    // No test of f > 0: a zero fraction gives alpha_b = 0, which compositeAdd4 leaves unchanged.
    if constexpr (kK == 3) {
        // A row's three fragment alphas min(alpha f, 1) in one multiply (the fourth lane is
        // unused; the fraction table is padded for it), the same values as one at a time.
        const simd::f32x4 a4 = simd::f32x4::splat(alpha), one = simd::f32x4::splat(1.0f);
        for (int rr = 0; rr < 3; ++rr, line += stride, frac += 3, fin += fin_stride) {
            const simd::f32x4 ab = simd::min(a4 * simd::f32x4::load(frac), one);
            const int d0 = compositeAdd4(line, rgb1, simd::broadcast<0>(ab));
            const int d1 = compositeAdd4(line + 4, rgb1, simd::broadcast<1>(ab));
            const int d2 = compositeAdd4(line + 8, rgb1, simd::broadcast<2>(ab));
            if constexpr (kTrack) fin[0] = uint8_t(d0), fin[1] = uint8_t(d1), fin[2] = uint8_t(d2);
        }
    } else {
        const int K = kK ? kK : k;
        for (int rr = 0; rr < K; ++rr, line += stride, frac += K, fin += fin_stride)
            for (int cc = 0; cc < K; ++cc) {
                const int done = AddOperator::composite(line + 4 * cc, rgb1, std::min(alpha * frac[cc], 1.0f));
                if constexpr (kTrack) fin[cc] = uint8_t(done);
            }
    }
}

template <class T>
class AddComposite {
public:
    AddComposite(const BandContext& ctx, const T* data)
        : t_(ctx.t), c_(ctx.c), log_(ctx.log), P_(ctx.P), pixels_(ctx.pixels), W_(ctx.W), band_lo_(ctx.band_lo),
          band_hi_(ctx.band_hi), fin_map_(ctx.fin_map), entries_(ctx), normals_(ctx.t, data) {}

    // The entries the block's cells read, to refresh before compositeBlock.
    EntryResolver<AddOperator>& entries() { return entries_; }

    // Composites the block's count cells of work in traversal order; their table slots were
    // prefetched by the cell source, so the misses of one block overlap instead of queueing.
    void compositeBlock(const CellWork* work, int count) {
        const CellProjection& P = P_;
        const int K = P.K, W = W_;
        const size_t stride = size_t(W) * 4, fs = t_.finished_stride;
        float* const pixels = pixels_;
        uint8_t* const fin_map = fin_map_;
        for (int k = 0; k < count; ++k) {
            const CellWork& w = work[k];
            const int fu = w.fu, fv = w.fv;
            float alpha_total = 0;
            uint32_t e;
            if (!entries_.visibleEntry(w, &e, &alpha_total)) continue;
            if (t_.audit_occlusion) c_.cells_changing += footprintOpen(w);
            const uint32_t color = normals_.fragmentColor(w, e, nullptr, 0.0f);
            const simd::f32x4 rgb1 = unpackColor(color);
            const float* frac = P.fractions(w.sx, w.sy);
            if (w.inside && !log_) {
                float* line = pixels + size_t(fv) * stride + size_t(fu) * 4;
                uint8_t* fin = fin_map ? fin_map + size_t(fv) * fs + size_t(fu) : nullptr;
                // The usual footprint (unit spacing, scale 1) unrolled; the map kept with occlusion.
                if (K == 3 && fin)
                    compositeFootprint<3, true>(line, stride, frac, rgb1, alpha_total, fin, fs);
                else if (K == 3)
                    compositeFootprint<3, false>(line, stride, frac, rgb1, alpha_total, fin, fs);
                else if (fin)
                    compositeFootprint<0, true>(line, stride, frac, rgb1, alpha_total, fin, fs, K);
                else
                    compositeFootprint<0, false>(line, stride, frac, rgb1, alpha_total, fin, fs, K);
                continue;
            }
            compositeClipped(w, frac, rgb1, color, alpha_total);
        }
    }

private:
    // Before drawing (RenderOptions::audit_occlusion): whether one covered pixel still takes light.
    bool footprintOpen(const CellWork& w) const {
        const int K = P_.K;
        const float* frac_audit = P_.fractions(w.sx, w.sy);
        bool open = false;
        for (int rr = 0; rr < K; ++rr)
            for (int cc = 0; cc < K; ++cc) {
                const int row = w.fv + rr, col = w.fu + cc;
                if (row < band_lo_ || row >= band_hi_ || col < 0 || col >= W_ || !(frac_audit[rr * K + cc] > 0)) continue;
                open |= pixels_[(size_t(row) * W_ + size_t(col)) * 4 + 3] < kFinishedAlpha;
            }
        return open;
    }

    // A footprint reaching out of the image or the band, or one whose changes are recorded.
    void compositeClipped(const CellWork& w, const float* frac, simd::f32x4 rgb1, uint32_t color, float alpha_total) {
        const int K = P_.K, W = W_, band_lo = band_lo_, band_hi = band_hi_;
        const size_t stride = size_t(W) * 4, fs = t_.finished_stride;
        for (int rr = 0; rr < K; ++rr) {
            const int row = w.fv + rr;
            if (row < band_lo || row >= band_hi) continue;
            float* line = pixels_ + size_t(row) * stride;
            for (int cc = 0; cc < K; ++cc) {
                const int col = w.fu + cc;
                const float f = frac[rr * K + cc];
                if (f <= 0 || col < 0 || col >= W) continue;
                const float b = std::min(alpha_total * f, 1.0f);
                // A finished pixel takes no more light here nor behind anything in front.
                if (log_ && line[4 * col + 3] < kFinishedAlpha)
                    log_->push_back({uint32_t(size_t(row) * size_t(W) + size_t(col)), color, floatBits(b)});
                const int done = AddOperator::composite(line + 4 * col, rgb1, b);
                if (fin_map_) fin_map_[size_t(row) * fs + size_t(col)] = uint8_t(done);
            }
        }
    }

    Traversal& t_;
    BandCounters& c_;
    std::vector<PixelEvent>* const log_;
    const CellProjection& P_;
    float* const pixels_;
    const int W_, band_lo_, band_hi_;
    uint8_t* const fin_map_;
    // Owned rather than referred to: one load less per cell on the hot path.
    EntryResolver<AddOperator> entries_;
    const RealNormals<T> normals_;
};

template <class T>
struct CompositeStep<AddOperator, T> {
    using type = AddComposite<T>;
};

}  // namespace isoplane

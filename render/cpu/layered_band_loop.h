// SPDX-License-Identifier: BSD-3-Clause
// The band loop of a scene of several layers (Traversal::layers, CompositeMode::Over): the band
// loop of render/cpu/band_loop.h with one volume scan, entry resolver and composite step per layer
// (each reading its layer's traversal: isovalue, quantization, intensity table, shading), so that
// the cells of every layer are drawn in one front-to-back pass. For each block in visibility order
// (the blocks straddling any layer) each layer whose isovalue the block straddles gathers its
// surface cells; the layers' lists, each in traversal order, are merged into that order, and a cell
// that straddles several isovalues is drawn layer by layer in ascending isovalue: a drawn fragment
// faces the eye, so the values rise along the view through it and the lower isovalue is crossed
// first. Every pixel thus receives the same fragments in the same sequence whatever the skipping
// and threads. The cells come from one source per layer: the volume scan, or each layer's kept
// surface cells (render/cpu/kept_cells.h), which give the same cells in the same order, so a
// layered turntable draws the scan's image bit for bit. Internal to the renderer.
#pragma once

#include <algorithm>
#include <memory>
#include <type_traits>
#include <vector>

#include "render/cpu/composite_over.h"
#include "render/cpu/entries.h"
#include "render/cpu/kept_cells.h"
#include "render/cpu/occlusion.h"
#include "render/cpu/volume_scan.h"

namespace isoplane {

// Source: each layer's cell source, VolumeScanSource<T, kCellQuant, OverOperator> or, with every
// layer's Traversal::surface_cells set, KeptCellSource<T, OverOperator>.
template <class T, bool kCellQuant, class Source = VolumeScanSource<T, kCellQuant, OverOperator>>
class LayeredBandLoop {
public:
    // Draws rows [row0, row1) of image from every layer of t.layers (see traverseBand).
    LayeredBandLoop(Traversal& t, int row0, int row1, Image& image, BandCounters& counters,
                    std::vector<PixelEvent>* log)
        : t_(t) {
        for (Traversal* layer : t.layers)
            layers_.push_back(std::make_unique<Layer>(*layer, t.blocks, row0, row1, image, counters, log));
    }

    void run() {
        Layer& first = *layers_.front();
        const BandContext& ctx = first.ctx;
        for (size_t visit = 0; visit < t_.blocks.size(); ++visit) {
            if (visit % kControlStride == kControlStride - 1 && stopRequested()) break;
            const BlockVisit& b = t_.blocks[visit];
            for (const auto& layer : layers_) layer->source.advance(visit);
            const int r0 = std::max(b.row0, ctx.band_lo), r1 = std::min(b.row1, ctx.band_hi - 1);
            const int c0 = std::max(b.col0, 0), c1 = std::min(b.col1, ctx.W - 1);
            if (r0 > r1 || c0 > c1) continue;
            const int owner_row = std::clamp(b.row0, 0, ctx.H - 1);
            const bool owner = owner_row >= ctx.band_lo && owner_row < ctx.band_hi;
            const uint32_t facing = facingLayers(t_.block_layers[visit]);
            if (!facing) {
                ctx.c.blocks_backfacing += owner;
                continue;
            }
            if (ctx.occlusion && rectFinished(ctx.fin_map, t_.finished_stride, r0, r1, c0, c1)) {
                ctx.c.blocks_occluded += owner;
                continue;
            }
            gatherLayers(b, facing, owner);
            mergeAndComposite();
        }
        if (t_.blocks_done) t_.blocks_done->fetch_add(t_.blocks.size() % kControlStride, std::memory_order_relaxed);
        for (const auto& layer : layers_) {
            ctx.c.surface_cells += layer->counts.surface_cells;
            ctx.c.cells_occluded += layer->counts.cells_occluded;
        }
    }

private:
    // One layer's units over its own traversal, and its share of the block being drawn.
    // blocks: the blocks the loop visits.
    struct Layer {
        Layer(Traversal& t, const std::vector<BlockVisit>& blocks, int row0, int row1, Image& image,
              BandCounters& counters, std::vector<PixelEvent>* log)
            : ctx(t, row0, row1, image, counters, log), data(static_cast<const T*>(t.data)),
              separate(separateSamples(t.values_type)), source(sourceFor(ctx, blocks)), composite(ctx, data),
              work(kWorkCells) {}
        static Source sourceFor(const BandContext& ctx, const std::vector<BlockVisit>& blocks) {
            if constexpr (std::is_constructible<Source, const BandContext&, const std::vector<BlockVisit>&>::value)
                return Source(ctx, blocks);
            else
                return Source(ctx);
        }
        BandContext ctx;
        const T* const data;
        const SeparateSamples separate;
        Source source;
        OverComposite<T> composite;
        std::vector<CellWork> work;
        int count = 0;
        ScanCounts counts;
    };

    // The layers of mask (bit L: layer L) whose cells of the block being visited may face the eye
    // (the kept cells' box of normals; the volume scan does not know, so every layer of mask).
    uint32_t facingLayers(uint32_t mask) const {
        uint32_t facing = 0;
        for (size_t L = 0; L < layers_.size(); ++L)
            if ((mask >> L & 1u) && !layers_[L]->source.blockFacesAway()) facing |= 1u << L;
        return facing;
    }

    // Each layer of mask (bit L: layer L) gathers block b's surface cells and refreshes their entries.
    void gatherLayers(const BlockVisit& b, uint32_t mask, bool owner) {
        bool counted = false;
        for (size_t L = 0; L < layers_.size(); ++L) {
            Layer& layer = *layers_[L];
            layer.count = 0;
            if (!(mask >> L & 1u)) continue;
            const BlockScan<T> s = makeBlockScan(layer.ctx, layer.data, layer.separate, layer.work.data(), b);
            if (owner && !counted) {
                layer.ctx.c.cells_visited += uint64_t(s.nx) * s.ny * s.nz;
                ++layer.ctx.c.blocks_visited;
                counted = true;
            }
            layer.count = layer.source.gather(s, layer.counts);
            layer.composite.entries().refreshStaleEntries(layer.work.data(), layer.count);
            layer.composite.prepareBlock(layer.work.data(), layer.count);
        }
    }

    // Whether cell a comes before cell b in traversal order (z outer, then y, then x, each rising
    // when d's component is >= 0).
    bool before(const CellWork& a, const CellWork& b) const {
        if (a.z != b.z) return fwd_[2] == (a.z < b.z);
        if (a.y != b.y) return fwd_[1] == (a.y < b.y);
        if (a.x != b.x) return fwd_[0] == (a.x < b.x);
        return false;
    }

    // The layers' cells of the block drawn in traversal order, a cell's layers in ascending order.
    // A block most layers do not straddle (nested surfaces seldom share a block's cells) has one
    // list, drawn as it is.
    void mergeAndComposite() {
        int only = -1, lists = 0;
        for (size_t L = 0; L < layers_.size(); ++L)
            if (layers_[L]->count > 0) only = int(L), ++lists;
        if (lists <= 1) {
            if (only >= 0) {
                Layer& layer = *layers_[size_t(only)];
                for (int k = 0; k < layer.count; ++k) layer.composite.compositeCell(k);
            }
            return;
        }
        std::array<int, kMaxSurfaceLayers> next{};
        for (;;) {
            int pick = -1;
            for (size_t L = 0; L < layers_.size(); ++L) {
                const Layer& layer = *layers_[L];
                if (next[L] == layer.count) continue;
                if (pick < 0 || before(layer.work[size_t(next[L])], layers_[size_t(pick)]->work[size_t(next[size_t(pick)])]))
                    pick = int(L);
            }
            if (pick < 0) return;
            Layer& layer = *layers_[size_t(pick)];
            layer.composite.compositeCell(next[size_t(pick)]++);
        }
    }

    // Counts the last kControlStride visits as done; true when the render is to stop.
    bool stopRequested() {
        if (t_.blocks_done) t_.blocks_done->fetch_add(kControlStride, std::memory_order_relaxed);
        return t_.cancelled();
    }

    Traversal& t_;
    const std::array<bool, 3> fwd_{t_.d[0] >= 0, t_.d[1] >= 0, t_.d[2] >= 0};  // traversal order per axis
    std::vector<std::unique_ptr<Layer>> layers_;
};

}  // namespace isoplane

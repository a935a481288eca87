// SPDX-License-Identifier: BSD-3-Clause
// The band loop: one band's traversal (traversal.h), for samples of type T, quantization
// kCellQuant and compositing operator Op (render/ops/operator.h). For each block in visibility order it skips a block
// that misses the band, faces away (kept cells) or whose pixel rectangle is finished (occlusion.h),
// then has the cell source put the block's surface cells in the work list, the entries refresh
// their stale ones in one batch, and the composite step draw them in traversal order. The units
// share the block's work list; each is a class of its own file, so that a new cell source,
// operator or sample type changes one of them. Internal to the renderer.
#pragma once

#include <algorithm>
#include <type_traits>
#include <vector>

#include "render/cpu/block_camera.h"
#include "render/cpu/composite_add.h"
#include "render/cpu/composite_coverage.h"
#include "render/cpu/composite_over.h"
#include "render/cpu/entries.h"
#include "render/cpu/kept_cells.h"
#include "render/cpu/occlusion.h"
#include "render/cpu/real_normals.h"
#include "render/cpu/volume_scan.h"

namespace isoplane {

// Source: the cell source (cell_source.h), VolumeScanSource<T, kCellQuant, Op> or
// KeptCellSource<T, Op>.
template <class T, bool kCellQuant, class Op, class Source>
class BandLoop {
public:
    // Draws rows [row0, row1) of image (see traverseBand), counting into counters.
    BandLoop(Traversal& t, int row0, int row1, Image& image, BandCounters& counters, std::vector<PixelEvent>* log)
        : ctx_(t, row0, row1, image, counters, log), data_(static_cast<const T*>(t.data)),
          separate_(separateSamples(t.values_type)), work_(kWorkCells), composite_(ctx_, data_) {}

    void run() {
        Source source(ctx_);
        runWith(source);
        ctx_.c.surface_cells += counts_.surface_cells;
        ctx_.c.cells_occluded += counts_.cells_occluded;
    }

private:
    using Composite = typename CompositeStep<Op, T>::type;

    void runWith(Source& source) {
        const Traversal& t = ctx_.t;
        BandCounters& c = ctx_.c;
        for (size_t visit = 0; visit < t.blocks.size(); ++visit) {
            if (visit % kControlStride == kControlStride - 1 && stopRequested()) break;
            const BlockVisit& b = t.blocks[visit];
            source.advance(visit);
            const int r0 = std::max(b.row0, ctx_.band_lo), r1 = std::min(b.row1, ctx_.band_hi - 1);
            const int c0 = std::max(b.col0, 0), c1 = std::min(b.col1, ctx_.W - 1);
            if (r0 > r1 || c0 > c1) continue;
            const int owner_row = std::clamp(b.row0, 0, ctx_.H - 1);
            const bool owner = owner_row >= ctx_.band_lo && owner_row < ctx_.band_hi;
            if (source.blockFacesAway()) {
                c.blocks_backfacing += owner;
                continue;
            }
            if (ctx_.occlusion && rectFinished(ctx_.fin_map, t.finished_stride, r0, r1, c0, c1)) {
                c.blocks_occluded += owner;
                continue;
            }
            if (t.perspective && !setBlockCamera(t, b, visit, ctx_.block)) continue;
            const int count = source.gather(enterBlock(b, owner), counts_);
            composite_.entries().refreshStaleEntries(work_.data(), count);
            composite_.compositeBlock(work_.data(), count);
        }
        if (t.blocks_done) t.blocks_done->fetch_add(t.blocks.size() % kControlStride, std::memory_order_relaxed);
    }

    // Counts the last kControlStride visits as done; true when the render is to stop.
    bool stopRequested() {
        if (ctx_.t.blocks_done) ctx_.t.blocks_done->fetch_add(kControlStride, std::memory_order_relaxed);
        return ctx_.t.cancelled();
    }

    // The block's scan constants; the block counted as entered by the band that owns it.
    BlockScan<T> enterBlock(const BlockVisit& b, bool owner) {
        const BlockScan<T> s = makeBlockScan(ctx_, data_, separate_, work_.data(), b);
        if (owner) {
            ctx_.c.cells_visited += uint64_t(s.nx) * s.ny * s.nz;
            ++ctx_.c.blocks_visited;
        }
        return s;
    }

    BandContext ctx_;
    const T* const data_;
    const SeparateSamples separate_;
    std::vector<CellWork> work_;
    Composite composite_;
    ScanCounts counts_;
};

}  // namespace isoplane

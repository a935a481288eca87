// SPDX-License-Identifier: BSD-3-Clause
// Front-to-back traversal of paper sections 3-4 with block skipping and occlusion culling
// (traversal.h): the entry points, which clear a band's rows, pick the instantiation of the
// band's sample type (render/cpu/band.h) and spread the kept cells' collection and entries over
// threads. The per-cell steps are the units of render/cpu/ (docs/design/cpu-kernels.md).
#include "render/traversal.h"

#include <algorithm>
#include <cstring>
#include <numeric>
#include <tuple>

#include "common/parallel.h"
#include "render/cpu/band.h"
#include "render/cpu/entries.h"
#include "render/ops/operators.h"

namespace isoplane {
namespace {

// The entries of the kept cells' distinct tuples [lo, hi) for t's compositing operator.
void prepareEntriesOf(Traversal& t, Image& image, BandCounters& counters, size_t lo, size_t hi,
                      IntensityTable::Slot** slots, bool look_up) {
    // A cut-away draws the cells of a part of the volume: their entries are computed as its
    // blocks meet them (the bands' batched look-ups), not every kept tuple's.
    if (t.cut) {
        for (size_t k = lo; k < hi; ++k) slots[k] = t.intensity->locate(t.surface_cells->distinct[k].data());
        return;
    }
    const BandContext ctx(t, 0, t.height, image, counters, nullptr);
    visitOperator(t.composite, [&](auto op) {
        EntryResolver<typename decltype(op)::type>(ctx).prepareEntries(lo, hi, slots, look_up);
    });
}

// The blocks sorted in ascending (bz, by, bx): the kept cells' storage order.
std::vector<BlockVisit> storageOrder(const std::vector<BlockVisit>& blocks) {
    std::vector<BlockVisit> order = blocks;
    std::sort(order.begin(), order.end(), [](const BlockVisit& a, const BlockVisit& b) {
        return std::tie(a.bz, a.by, a.bx) < std::tie(b.bz, b.by, b.bx);
    });
    return order;
}

// Places the blocks holding cells in out (out.blocks, out.block_index, each block's first cell)
// from their counts; kept[b]: block b's index in out.blocks, or -1.
void placeBlocks(const std::vector<BlockVisit>& order, const std::vector<uint32_t>& counts, SurfaceCells& out,
                 std::vector<int32_t>& kept) {
    const size_t blocks = order.size();
    kept.assign(blocks, -1);
    out.blocks.reserve(size_t(std::count_if(counts.begin(), counts.end(), [](uint32_t n) { return n > 0; })));
    uint32_t first = 0;
    for (size_t b = 0; b < blocks; ++b) {
        if (counts[b] == 0) continue;
        const BlockVisit& v = order[b];
        const std::array<size_t, 3>& nb = out.blocks_per_axis;
        kept[b] = int32_t(out.blocks.size());
        out.block_index[v.bx + nb[0] * (v.by + nb[1] * size_t(v.bz))] = kept[b];
        out.blocks.emplace_back();
        out.blocks.back().first = first;
        first += counts[b];
    }
}

// Whether the table's answers for cells' distinct tuples are still to be looked up (then sized
// for the entries' tasks to fill).
bool startAnswers(const SurfaceCells& cells) {
    if (cells.answers_ready) return false;
    cells.answers.resize(cells.distinct.size());
    return true;
}

}  // namespace

void traverseBand(Traversal& t, int row0, int row1, Image& image, BandCounters& out, std::vector<PixelEvent>* log) {
    // Counted on the stack: bands' counters sit side by side in memory, and updating them in place
    // from several threads would share their cache lines.
    BandCounters counters;
    if (log) log->clear();
    const int lo = std::max(row0, 0), hi = std::min(row1, image.height);
    if (t.clear_image && hi > lo)
        std::memset(image.pixel(0, lo), 0, size_t(hi - lo) * size_t(image.width) * 4 * sizeof(float));
    if (t.finished && hi > lo) std::memset(t.finished + size_t(lo) * t.finished_stride, 0, size_t(hi - lo) * t.finished_stride);
    if (t.coverage && hi > lo) {
        const size_t row_masks = size_t(image.width) * size_t(t.layer_count) * (t.layer_depths ? 2 : 1);
        std::memset(t.coverage + size_t(lo) * row_masks, 0, size_t(hi - lo) * row_masks * 2);
    }
    if (t.cut && t.cut->cap && t.coverage) {
        // The cut faces are in front of every fragment drawn (cutaway.h): drawn first.
        const CapTarget target{image.width, image.rgba.data(), t.coverage, t.finished, t.finished_stride};
        counters.pixels_capped += drawCaps(*t.cut, t.cap_samples, lo, hi, target, log);
    }
    if (t.cut && t.exposed) exposeRows(*t.cut, lo, hi, image.width, t.exposed);
    if (t.surface_cells) {
        traverseKeptBand(t, row0, row1, image, counters, log);
    } else {
        dispatchSamples(t, [&](auto kind) {
            using K = decltype(kind);
            traverseBandOf<typename K::Type, K::kCell>(t, row0, row1, image, counters, log);
        });
    }
    out = counters;
}

void prepareSurfaceEntries(Traversal& t, Image& image, int threads, std::vector<IntensityTable::Slot*>& slots,
                           BandCounters& counters) {
    const SurfaceCells& cells = *t.surface_cells;
    slots.assign(cells.distinct.size(), nullptr);
    threads = std::max(threads, 1);
    const size_t n = cells.distinct.size(), chunks = std::min(n, size_t(threads) * 4);
    // A cut frame looks no answers up (prepareEntriesOf), so it leaves them to the next uncut one.
    const bool look_up = !t.cut && startAnswers(cells);
    std::vector<BandCounters> parts(chunks);
    runTasks(chunks, threads, [&](size_t c) {
        prepareEntriesOf(t, image, parts[c], n * c / chunks, n * (c + 1) / chunks, slots.data(), look_up);
    });
    if (!t.cut) cells.answers_ready = true;
    for (const BandCounters& p : parts) {
        counters.distinct_entries += p.distinct_entries;
        counters.table_entries += p.table_entries;
    }
    t.cached_slots = slots.data();
    if (!t.cut) t.batch_stale_entries = false;  // else the frame plan's choice, as for the scan
}

void prepareSurfaceEntries(const std::vector<Traversal*>& ts, Image& image, int threads,
                           const std::vector<std::vector<IntensityTable::Slot*>*>& slots, BandCounters& counters) {
    threads = std::max(threads, 1);
    struct Chunk {
        size_t layer, lo, hi;
    };
    std::vector<Chunk> chunks;
    std::vector<uint8_t> look_up;
    for (size_t L = 0; L < ts.size(); ++L) {
        look_up.push_back(!ts[L]->cut && startAnswers(*ts[L]->surface_cells));
        const size_t n = ts[L]->surface_cells->distinct.size(), parts = std::min(n, size_t(threads) * 4);
        slots[L]->assign(n, nullptr);
        for (size_t c = 0; c < parts; ++c) chunks.push_back({L, n * c / parts, n * (c + 1) / parts});
    }
    std::vector<BandCounters> parts(chunks.size());
    runTasks(chunks.size(), threads, [&](size_t c) {
        const Chunk& k = chunks[c];
        prepareEntriesOf(*ts[k.layer], image, parts[c], k.lo, k.hi, slots[k.layer]->data(), look_up[k.layer]);
    });
    for (const Traversal* t : ts)
        if (!t->cut) t->surface_cells->answers_ready = true;
    for (const BandCounters& p : parts) {
        counters.distinct_entries += p.distinct_entries;
        counters.table_entries += p.table_entries;
    }
    for (size_t L = 0; L < ts.size(); ++L) {
        ts[L]->cached_slots = slots[L]->data();
        ts[L]->batch_stale_entries = false;
    }
}

bool collectSurfaceCells(Traversal& t, Image& image, int threads, uint64_t max_cells, SurfaceCells& out) {
    // Two passes over chunks of blocks in parallel: count each block's cells, then write them
    // where the counts place them, so that the arrays are allocated once and first touched by the
    // threads that fill them.
    // The cells are stored in ascending (bz, by, bx) block order, whatever the first view: every
    // view visits the blocks in nested loops over z, y and x, each rising or falling, so that it
    // reads the arrays in runs forward or backward, which the processor's prefetchers follow.
    threads = std::max(threads, 1);
    const std::vector<BlockVisit> order = storageOrder(t.blocks);
    const size_t blocks = order.size(), chunks = std::min(blocks, size_t(threads) * 8);
    auto forChunks = [&](auto&& perChunk) {
        runTasks(chunks, threads, [&](size_t c) {
            const size_t b0 = blocks * c / chunks, b1 = blocks * (c + 1) / chunks;
            dispatchSamples(t, [&](auto kind) { perChunk(kind, b0, b1); });
        });
    };
    std::vector<uint32_t> counts(blocks);
    forChunks([&](auto kind, size_t b0, size_t b1) {
        using K = decltype(kind);
        countSurfaceCellsOf<typename K::Type, K::kCell>(t, image, order.data() + b0, b1 - b0, counts.data() + b0);
    });
    const uint64_t total = std::accumulate(counts.begin(), counts.end(), uint64_t(0));
    if (total > max_cells || total > UINT32_MAX || t.cancelled()) return false;
    std::vector<int32_t> kept;
    placeBlocks(order, counts, out, kept);
    LargeArray<std::array<uint8_t, 8>> tuples(total);
    out.x = LargeArray<uint8_t>(total);
    if (out.has_offset) out.offset = LargeArray<float>(total);
    if (out.has_normal) out.normal = LargeArray<float>(3 * total);
    forChunks([&](auto kind, size_t b0, size_t b1) {
        using K = decltype(kind);
        fillSurfaceCellsOf<typename K::Type, K::kCell>(t, image, order.data() + b0, kept.data() + b0, b1 - b0, out,
                                                       tuples);
    });
    if (t.cancelled()) return false;
    out.indexTuples(tuples);
    return true;
}

}  // namespace isoplane

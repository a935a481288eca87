// SPDX-License-Identifier: BSD-3-Clause
// The kept cells, a cell source (render/cpu/cell_source.h): a block's surface cells read from the
// cells collected for this isovalue, table and quantization (surface_cells.h) instead of the
// samples, with their tuples, plane offsets and real normals; the same cells in the same order as
// the volume scan gives. Only the view-dependent work is left: the footprint, the occlusion test
// and the intensity slot, read through the cell's distinct-tuple index (Traversal::cached_slots).
// The next block's cells are located and prefetched while this one is drawn: a view runs through
// the blocks in another order than they are stored. Internal to the renderer.
#pragma once

#include <cstdint>
#include <cstring>
#include <vector>

#include "render/cpu/cell_source.h"
#include "render/cutaway_rows.h"

namespace isoplane {

// The kept cells of block b of cells, or nullptr when it holds none.
inline const SurfaceCells::Block* keptBlock(const SurfaceCells& cells, const BlockVisit& b) {
    const std::array<size_t, 3>& nb = cells.blocks_per_axis;
    const int32_t k = cells.block_index[b.bx + nb[0] * (b.by + nb[1] * size_t(b.bz))];
    return k >= 0 ? &cells.blocks[size_t(k)] : nullptr;
}

// The arrays of the kept cells a gather reads, in locals of the gather: the work list's stores
// may alias anything read through a reference, which would be reloaded for every cell.
struct KeptArrays {
    explicit KeptArrays(const SurfaceCells& cells)
        : xs(cells.x.data()), tuples(cells.tuple.data()), distinct(cells.distinct.data()),
          offsets(cells.has_offset ? cells.offset.data() : nullptr),
          normals(cells.has_normal ? cells.normal.data() : nullptr) {}
    // Kept cell c's fields into w: its tuple's values (tuple = tuples[c]), plane offset and normal.
    [[gnu::always_inline]] void copyTo(uint32_t c, uint32_t tuple, CellWork& w) const {
        std::memcpy(w.q, distinct[tuple].data(), 8);
        if (offsets) w.offset = offsets[c];
        if (normals) std::memcpy(w.shade, normals + 3 * size_t(c), sizeof w.shade);
    }
    const uint8_t* const xs;
    const uint32_t* const tuples;
    const std::array<uint8_t, 8>* const distinct;
    const float* const offsets;
    const float* const normals;
};

template <class T, class Op>
class KeptCellSource {
public:
    // ctx.t.surface_cells must be set. The band loop visits ctx.t.blocks.
    explicit KeptCellSource(const BandContext& ctx) : KeptCellSource(ctx, ctx.t.blocks) {}
    // The band loop visits blocks (a layered scene's blocks straddling any layer, which the first
    // layer's traversal holds); each gathered cell carries its position (CellWork::x, y, z), by
    // which the layers' cells are merged when ctx.t is one layer of several.
    KeptCellSource(const BandContext& ctx, const std::vector<BlockVisit>& blocks)
        : t_(ctx.t), P_(ctx.P), ctx_block_(ctx.block), cells_(*ctx.t.surface_cells), blocks_(blocks),
          keep_position_(ctx.t.layer_count > 1 || ctx.t.layer_depths) {
        next_ = blocks_.empty() ? nullptr : keptBlock(cells_, blocks_[0]);
    }

    void advance(size_t visit) {
        current_ = next_;
        if (visit + 1 < blocks_.size()) {
            next_ = keptBlock(cells_, blocks_[visit + 1]);
            if (next_) cells_.prefetch(*next_);
        }
    }
    // A perspective frame's boxes each have their own direction: no test for the whole block. A
    // cut-away exposing the inside (t_.exposed) draws the back sides of blocks facing away.
    bool blockFacesAway() const {
        return current_ && !t_.perspective && !t_.exposed && cells_.facesAway(*current_, t_.d);
    }

    int gather(const BlockScan<T>& scan, ScanCounts& counts) {
        const SurfaceCells::Block* const cached = current_;
        if (!cached) return 0;
        if (t_.perspective) return gatherBox(scan, counts);
        if (t_.cut) return gatherCut(scan, counts);
        // The scan constants, the arrays and the counters in locals: the stores into the work
        // list may alias anything read through a reference (scan, t_, cells), which would
        // otherwise be reloaded for every cell.
        const BlockScan<T> s = scan;
        const KeptArrays kept(cells_);
        const uint8_t* const xs = kept.xs;
        IntensityTable::Slot* const* const slots = t_.cached_slots;
        ScanCounts block;  // in a local, for the same reason
        const bool keep_position = keep_position_;
        int count = 0;
        // Inlined with its rows' loop: out of line, every cell reloaded the arrays and counters
        // through the closure, since the work list's stores may alias what it refers to.
        forHeldRowsInOrder(s, cached->rows_held, [&](int ly, int lz) __attribute__((always_inline)) {
            const int row = ly + kBlockCells * lz;
            const uint32_t begin = cached->first + cached->row_start[row];
            const uint32_t end = cached->first + cached->row_start[row + 1];
            const simd::f64x2 m_uv = rowMarker(s, P_, t_.global_origin, s.y0 + size_t(ly), s.z0 + size_t(lz));
            for (uint32_t k = 0; k < end - begin; ++k) {
                const uint32_t c = s.fwd_x ? begin + k : end - 1 - k;
                CellWork& w = s.work[count];
                if (!placeCell<Op>(s, P_, m_uv, xs[c], w, block)) continue;
                ++count;
                // Central normals of magnified cells are evaluated per pixel from the samples, and
                // the layers' cells are merged by position.
                if (s.keep_position || keep_position)
                    w.x = uint32_t(s.x0 + xs[c]), w.y = uint32_t(s.y0 + size_t(ly)), w.z = uint32_t(s.z0 + size_t(lz));
                const uint32_t tuple = kept.tuples[c];
                w.slot = slots[tuple];
                __builtin_prefetch(w.slot);
                kept.copyTo(c, tuple, w);
            }
        });
        counts.surface_cells += block.surface_cells;
        counts.cells_occluded += block.cells_occluded;
        return count;
    }

private:
    // gather of a block in a frame with a cut-away (t_.cut): the cells beyond the kept region
    // left out and those its boundary crosses marked (CellWork::cut, with their positions, which
    // their cut masks read), by the block's cut rows (render/cutaway_rows.h), as the volume scan.
    [[gnu::noinline]] int gatherCut(const BlockScan<T>& s, ScanCounts& counts) {
        const SurfaceCells::Block& cached = *current_;
        const KeptArrays kept(cells_);
        const uint8_t* const xs = kept.xs;
        IntensityTable::Slot* const* const slots = t_.cached_slots;
        const size_t first[3] = {s.x0 + t_.global_origin[0], s.y0 + t_.global_origin[1], s.z0 + t_.global_origin[2]};
        const int n[3] = {s.nx, s.ny, s.nz};
        CutRows cut_rows;
        cut_rows.plan(t_.cut, first, n);
        ScanCounts block;
        int count = 0;
        forHeldRowsInOrder(s, cached.rows_held, [&](int ly, int lz) {
            const int row = ly + kBlockCells * lz;
            const uint32_t begin = cached.first + cached.row_start[row], end = cached.first + cached.row_start[row + 1];
            CutRow cut_row;
            if (!cut_rows.row(ly, lz, cut_row)) return;
            const simd::f64x2 m_uv = rowMarker(s, P_, t_.global_origin, s.y0 + size_t(ly), s.z0 + size_t(lz));
            for (uint32_t k = 0; k < end - begin; ++k) {
                const uint32_t c = s.fwd_x ? begin + k : end - 1 - k;
                const int i = xs[c];
                if (!(cut_row.kept >> i & 1)) continue;
                const BoxSide side = cut_rows.cell(cut_row, i, ly, lz);
                if (side == BoxSide::Outside) continue;
                CellWork& w = s.work[count];
                if (!placeCell<Op>(s, P_, m_uv, i, w, block)) continue;
                ++count;
                w.cut = side == BoxSide::Cut;
                const size_t x = s.x0 + size_t(i), y = s.y0 + size_t(ly), z = s.z0 + size_t(lz);
                w.x = uint32_t(x), w.y = uint32_t(y), w.z = uint32_t(z);
                const uint32_t tuple = kept.tuples[c];
                w.slot = slots[tuple];
                kept.copyTo(c, tuple, w);
            }
        });
        counts.surface_cells += block.surface_cells;
        counts.cells_occluded += block.cells_occluded;
        return count;
    }

    // gather of a perspective box (s: its cells and order, applyBlockCamera), a part of its
    // block: the kept rows it crosses, each cut to the box's x range, in the box's order (rising
    // or falling, or split at the eye's cell as gatherBoxRow splits), with the box's exact markers.
    // No intensity slot: a box computes its own entries.
    [[gnu::noinline]] int gatherBox(const BlockScan<T>& s, ScanCounts& counts) {
        const SurfaceCells::Block& cached = *current_;
        const KeptArrays kept(cells_);
        const uint8_t* const xs = kept.xs;
        // The box's cell offset within its block (blocks start every kBlockCells cells from cell_origin).
        const int ox = int((s.x0 - t_.cell_origin[0]) % kBlockCells), oy = int((s.y0 - t_.cell_origin[1]) % kBlockCells),
                  oz = int((s.z0 - t_.cell_origin[2]) % kBlockCells);
        ScanCounts block;
        int count = 0;
        const ExactMarkers& markers = ctx_block_.markers;
        auto take = [&](uint32_t c, int ly, int lz, const MarkerRow& m_row) {
            CellWork& w = s.work[count];
            if (!placeBoxCell<Op>(s, P_, markers, m_row, int(xs[c]) - ox, w, block)) return;
            ++count;
            w.x = uint32_t(s.x0 + size_t(int(xs[c]) - ox)), w.y = uint32_t(s.y0 + size_t(ly)), w.z = uint32_t(s.z0 + size_t(lz));
            w.slot = nullptr;
            kept.copyTo(c, kept.tuples[c], w);
        };
        forRowsInOrder(s, [&](int ly, int lz) {
            const int row = (oy + ly) + kBlockCells * (oz + lz);
            uint32_t begin = cached.first + cached.row_start[row], end = cached.first + cached.row_start[row + 1];
            while (begin < end && xs[begin] < ox) ++begin;
            while (end > begin && xs[end - 1] >= ox + s.nx) --end;
            if (begin == end) return;
            const MarkerRow m_row = boxMarkerRow(s, markers, t_.global_origin, s.y0 + size_t(ly), s.z0 + size_t(lz));
            if (s.split_x > 0) {
                uint32_t mid = begin;  // the first cell at or beyond the eye's
                while (mid < end && xs[mid] < ox + s.split_x) ++mid;
                for (uint32_t c = mid; c < end; ++c) take(c, ly, lz, m_row);
                for (uint32_t c = mid; c-- > begin;) take(c, ly, lz, m_row);
            } else if (s.fwd_x) {
                for (uint32_t c = begin; c < end; ++c) take(c, ly, lz, m_row);
            } else {
                for (uint32_t c = end; c-- > begin;) take(c, ly, lz, m_row);
            }
        });
        counts.surface_cells += block.surface_cells;
        counts.cells_occluded += block.cells_occluded;
        return count;
    }

    const Traversal& t_;
    const CellProjection& P_;
    const BlockCamera& ctx_block_;  // a perspective frame's current box
    const SurfaceCells& cells_;
    const std::vector<BlockVisit>& blocks_;
    const bool keep_position_;
    const SurfaceCells::Block* current_ = nullptr;
    const SurfaceCells::Block* next_ = nullptr;
};

}  // namespace isoplane

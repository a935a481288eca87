// SPDX-License-Identifier: BSD-3-Clause
// The surface-cell collection (surface_cells.h): the surface cells of a block found by the volume
// scan's functions, in rising z, y and x, with what does not depend on the view: the tuple, x
// within the block, and for the coverage pipeline the plane offset and the real normal, computed
// as the composite steps compute them; and the block's rows and its box of U = N / S for the
// back-face test. So the kept cells give the bands the cells, tuples, offsets and normals the
// volume scan would. Counting and filling are separate passes (the arrays are allocated once,
// then filled by the threads that first touch them). Internal to the renderer.
#pragma once

#include <cmath>
#include <cstring>
#include <vector>

#include "render/cpu/real_normals.h"
#include "render/cpu/volume_scan.h"

namespace isoplane {

template <class T, bool kCellQuant>
class SurfaceCollector {
public:
    // ctx: a band over the whole image (its pixels are not written).
    explicit SurfaceCollector(const BandContext& ctx)
        : ctx_(ctx), t_(ctx.t), data_(static_cast<const T*>(ctx.t.data)), separate_(separateSamples(ctx.t.values_type)),
          normals_(ctx.t, data_), work_(kWorkCells), tuples_(8 * kWorkCells), found_(kWorkCells) {}

    // The number of surface cells of block b.
    uint32_t countBlock(const BlockVisit& b) {
        const BlockScan<T> s = gridScan(b);
        BlockAbove above;
        blockAbove(t_, s, above);
        uint32_t n = 0;
        for (int lz = 0; lz < s.nz; ++lz)
            for (int ly = 0; ly < s.ny; ++ly) n += uint32_t(__builtin_popcount(rowCells(above, ly, lz, s.nx)));
        return n;
    }

    // Writes block b's surface cells to out from block.first on, in rising z, y and x, with their
    // tuples into tuples, and block's rows and box.
    void fillBlock(const BlockVisit& b, SurfaceCells& out, LargeArray<std::array<uint8_t, 8>>& tuples,
                   SurfaceCells::Block& block) {
        const BlockScan<T> s = gridScan(b);
        BlockAbove above;
        blockAbove(t_, s, above);
        int count = 0;
        for (int lz = 0; lz < kBlockCells; ++lz)
            for (int ly = 0; ly < kBlockCells; ++ly) {
                block.row_start[ly + kBlockCells * lz] = uint16_t(count);
                if (lz >= s.nz || ly >= s.ny) continue;
                uint32_t mask = rowCells(above, ly, lz, s.nx);
                const size_t y = s.y0 + size_t(ly), z = s.z0 + size_t(lz);
                const Rows<T> rows = rowsAt(s, y, z);
                while (mask) {
                    const int i = takeNextCell(mask, true);
                    CellWork& w = work_[size_t(count)];
                    w.x = uint32_t(s.x0 + size_t(i)), w.y = uint32_t(y), w.z = uint32_t(z);
                    keepValues(t_, s, rows, i, w);
                    quantizeTuple<kCellQuant>(t_, s, rows, i, w.q);
                    std::memcpy(&tuples_[8 * size_t(count++)], w.q, 8);
                }
            }
        block.row_start[kBlockCells * kBlockCells] = uint16_t(count);
        for (int k = 0; k < 3; ++k) block.facing_lo[k] = HUGE_VAL, block.facing_hi[k] = -HUGE_VAL;
        t_.table->lookupFullBatch(tuples_.data(), size_t(count), found_.data());
        for (int k = 0; k < count; ++k) {
            const CellWork& w = work_[size_t(k)];
            collectCell(w, found_[size_t(k)], out, block.first + uint32_t(k), block);
            std::memcpy(tuples[block.first + uint32_t(k)].data(), w.q, 8);
            out.x[block.first + uint32_t(k)] = uint8_t(w.x - s.x0);
        }
    }

private:
    // Block b's whole grid of cells, whatever the camera: a perspective frame's box is a part of
    // a block, and the cells kept serve every view.
    BlockScan<T> gridScan(const BlockVisit& b) const {
        BlockScan<T> s = makeGridScan(t_, data_, b);
        s.load_values = separate_.values;
        return s;
    }

    // crossingOffset(n, q, level) through tuple_offsets_; n is the table's normal of q.
    bool tupleOffset(const float n[3], const uint8_t q[8], double* offset) {
        if (tuple_offsets_.empty()) tuple_offsets_.resize(4096);
        uint64_t key;
        std::memcpy(&key, q, 8);
        TupleOffset& memo = tuple_offsets_[size_t((key * 0x9E3779B97F4A7C15ull) >> 52)];
        if (!memo.valid || memo.tuple != key) {
            memo.tuple = key;
            memo.valid = true;
            memo.has_crossing = crossingOffset(n, q, t_.level, &memo.offset);
        }
        *offset = memo.offset;
        return memo.has_crossing;
    }

    // The cell w with table entry found, as cell `index` of out: its offset and normal when the
    // pipeline uses them, computed as the composite steps compute them (planeOffset,
    // RealNormals::realNormal); its U = N / S widens the block's box.
    void collectCell(const CellWork& w, const LookupResult& found, SurfaceCells& out, uint32_t index,
                     SurfaceCells::Block& block) {
        float offset = 0, normal[3] = {0, 0, 0};
        if (found.flags & kFlagMissing) {
            block.always_read = true;
        } else {
            const float* n = found.plane.normal;
            for (int k = 0; k < 3; ++k) {
                const double u = n[k] * t_.inv_spacing[k];
                block.facing_lo[k] = std::min(block.facing_lo[k], u), block.facing_hi[k] = std::max(block.facing_hi[k], u);
            }
            double tuple_offset;
            const bool has_shape = out.has_offset && tupleOffset(n, w.q, &tuple_offset);
            if (has_shape) {
                FragmentShape shape{};
                std::copy(n, n + 3, shape.normal);
                shape.rho = float(tuple_offset);
                offset = planeOffset(shape, w.value, w.iso);
            }
            if (out.has_normal && !normals_.realNormal(w, has_shape ? n : nullptr, offset, normal))
                normal[0] = normal[1] = normal[2] = 0;
        }
        if (out.has_offset) out.offset.data()[index] = offset;
        if (out.has_normal) std::copy(normal, normal + 3, out.normal.data() + 3 * size_t(index));
    }

    const BandContext ctx_;
    const Traversal& t_;
    const T* const data_;
    const SeparateSamples separate_;
    const RealNormals<T> normals_;
    std::vector<CellWork> work_;
    std::vector<uint8_t> tuples_;
    std::vector<LookupResult> found_;
    // The collection's crossingOffset results by tuple, direct-mapped: a scene has far fewer
    // distinct tuples than surface cells (the sphere 512: 18 k for 1.09 M).
    struct TupleOffset {
        uint64_t tuple = 0;
        double offset = 0;
        bool valid = false, has_crossing = false;
    };
    std::vector<TupleOffset> tuple_offsets_;
};

}  // namespace isoplane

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

#include "render/cpu/pending_plane_offsets.h"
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
        for (int lz = 0; lz < kBlockCells; ++lz) {
            uint32_t held = 0;  // the layer's rows holding a cell
            for (int ly = 0; ly < kBlockCells; ++ly) {
                block.row_start[ly + kBlockCells * lz] = uint16_t(count);
                if (lz >= s.nz || ly >= s.ny) continue;
                uint32_t mask = rowCells(above, ly, lz, s.nx);
                held |= uint32_t(mask != 0) << ly;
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
            block.rows_held[lz] = uint8_t(held);
        }
        block.row_start[kBlockCells * kBlockCells] = uint16_t(count);
        for (int k = 0; k < 3; ++k) block.facing_lo[k] = HUGE_VAL, block.facing_hi[k] = -HUGE_VAL;
        t_.table->lookupFullBatch(tuples_.data(), size_t(count), found_.data());
        if (out.has_offset) computeOffsets(count);
        for (int k = 0; k < count; ++k) {
            const CellWork& w = work_[size_t(k)];
            collectCell(w, found_[size_t(k)], out, block.first + uint32_t(k), block, size_t(k));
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

    // The plane offsets of the block's count cells of work (found_ their entries) into offset_,
    // where their tuple has a plane through its edge crossings (has_shape_), else 0: computed as
    // the composite steps compute them (planeOffset), several cells a vector.
    void computeOffsets(int count) {
        PendingPlaneOffsets pending(eight_lanes_);
        for (int k = 0; k < count; ++k) {
            const CellWork& w = work_[size_t(k)];
            const LookupResult& found = found_[size_t(k)];
            offset_[size_t(k)] = 0;
            double tuple_offset = 0;  // set where tupleOffset is true
            has_shape_[size_t(k)] = !(found.flags & kFlagMissing) && tupleOffset(found.plane.normal, w.q, &tuple_offset);
            if (!has_shape_[size_t(k)]) continue;
            FragmentShape& shape = shapes_[size_t(k)];  // planeOffset reads its normal and rho only
            const float* n = found.plane.normal;
            shape.normal[0] = n[0], shape.normal[1] = n[1], shape.normal[2] = n[2];
            shape.rho = float(tuple_offset);
            pending.add(shape, w, &offset_[size_t(k)]);
        }
        pending.finish();
    }

    // The cell w (the block's cell k) with table entry found, as cell `index` of out: its offset
    // (computeOffsets) and normal when the pipeline uses them, computed as the composite steps
    // compute them (RealNormals::realNormal); its U = N / S widens the block's box.
    void collectCell(const CellWork& w, const LookupResult& found, SurfaceCells& out, uint32_t index,
                     SurfaceCells::Block& block, size_t k) {
        float offset = 0, normal[3] = {0, 0, 0};
        if (found.flags & kFlagMissing) {
            block.always_read = true;
        } else {
            const float* n = found.plane.normal;
            for (int a = 0; a < 3; ++a) {
                const double u = n[a] * t_.inv_spacing[a];
                block.facing_lo[a] = std::min(block.facing_lo[a], u), block.facing_hi[a] = std::max(block.facing_hi[a], u);
            }
            const bool has_shape = out.has_offset && has_shape_[k];
            if (has_shape) offset = offset_[k];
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
    // computeOffsets' results and the shapes they read, by the block's cell.
    std::vector<FragmentShape> shapes_ = std::vector<FragmentShape>(kWorkCells);
    std::vector<float> offset_ = std::vector<float>(kWorkCells);
    std::vector<uint8_t> has_shape_ = std::vector<uint8_t>(kWorkCells);
    const bool eight_lanes_ = ISOPLANE_MASKS_AVX2 && maskKernel() != MaskKernel::Baseline;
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

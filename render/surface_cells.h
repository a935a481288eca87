// SPDX-License-Identifier: BSD-3-Clause
// The surface cells of one isovalue, kept for the images of a sequence (a turntable, a list of
// views). Most of a cell's work in the traversal does not depend on the view: finding that the
// cell straddles the level (paper section 3), its quantized tuple (sections 3 and 5.1), and beyond
// the paper the plane offset from its real samples (coverage.h, planeOffset) and its real normal
// (central differences or the trilinear gradient). The first image of an isovalue computes these
// once for every surface cell; the next images read them instead of the volume and only do what
// the view changes: the footprint, the occlusion tests, the intensity entry, the masks or the
// projection table's shares, and the compositing. The fragments, their order and their values are
// those of the traversal without the cache, so the images are identical bit for bit.
//
// Beside the cells, each block keeps the box of its cells' vectors U = N / S (section 5.2): when
// U.d <= 0 for every corner of the box, every cell of the block faces away from the eye, draws
// nothing, and the block is skipped before its cells are read (statistics: blocks_backfacing).
//
// Memory: 5 bytes a surface cell with the paper's pipeline and 21 with the coverage pipeline's
// offsets and real normals, 8 bytes a distinct tuple, 192 bytes a block holding cells and 4 bytes
// a min-max block (the sphere 512: 1.09 M cells, 18 k distinct tuples; 7 and 25 MB).
// Internal to the renderer: renderer.cpp keeps it, render/cpu/surface_collection.h fills it and
// render/cpu/kept_cells.h reads it.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <vector>

#include "common/large_array.h"
#include "render/minmax_blocks.h"
#include "render/quantize.h"
#include "runtime/isoplane.h"

namespace isoplane {

enum class CompositeMode : uint8_t;
enum class NormalSource : uint8_t;

// Everything the cells' tuples, offsets and normals depend on besides the volume (which the
// renderer that keeps them owns): built again when one of these changes.
struct SurfaceCellsKey {
    double iso = 0;
    const void* table = nullptr;  // the isoplane table's address, as the intensity table keys it
    int r = 0;
    double level = 0;
    QuantMode quant = QuantMode::Cell;
    double clamp_step = 0, window_lo = 0, window_hi = 0;  // the map of clamp and scale modes
    uint8_t composite = 0, normals = 0;
    bool operator==(const SurfaceCellsKey& o) const;
};

struct SurfaceCells {
    SurfaceCellsKey key;
    // A block holding surface cells: its cells are first + row_start[ly + kBlockCells * lz] ..
    // first + row_start[ly + kBlockCells * lz + 1] for the cell row (ly, lz) of the block, each
    // row in rising x.
    struct Block {
        uint32_t first = 0;
        uint16_t row_start[kBlockCells * kBlockCells + 1] = {};
        // Bit ly of rows_held[lz]: cell row (ly, lz) holds a cell. A view visits the rows that
        // do, and most of a block's 64 rows hold none (the surface passes through a block).
        uint8_t rows_held[kBlockCells] = {};
        // The box of the cells' U = N / S per axis (double, as the back-face test computes it).
        double facing_lo[3] = {0, 0, 0}, facing_hi[3] = {0, 0, 0};
        // A cell's tuple has no entry (a scene table without its class): the block is always
        // read, so that the render reports it as the traversal without the cache does.
        bool always_read = false;
    };
    std::array<size_t, 3> blocks_per_axis{0, 0, 0};  // the min-max blocks' counts
    std::vector<int32_t> block_index;  // per min-max block (MinMaxBlocks::index): into blocks, or -1
    std::vector<Block> blocks;
    // Per cell, in huge-page memory written by the threads that collect the cells.
    LargeArray<uint32_t> tuple;                 // the quantized tuple: its index in distinct
    LargeArray<uint8_t> x;                      // x within the block
    LargeArray<float> offset;                   // coverage: the plane offset rho (planeOffset)
    // Real normals (NormalSource Gradient or Central): the outward shading normal in world
    // orientation, 3 per cell; (0, 0, 0): shade with the table's normal, the entry's colour.
    LargeArray<float> normal;
    bool has_offset = false, has_normal = false;
    // More than the most cells to keep (RenderOptions::max_kept_surface_cells): nothing kept, and
    // the images of this key scan the volume.
    bool too_many = false;
    // The cells' distinct tuples, in order of first appearance. Each image computes their
    // intensity entries once before its traversal (the paper's intensity table, section 4.2), and
    // a cell reads its slot through its index instead of locating its tuple.
    std::vector<std::array<uint8_t, 8>> distinct;
    // The table's answers for distinct (Table::lookupFull), which do not depend on the view: looked
    // up by the first image that computes the entries (prepareSurfaceEntries), read by the later
    // ones, whose entries then cost the view's part alone. Written while the cells are read-only
    // to the bands, before them.
    mutable std::vector<LookupResult> answers;
    mutable bool answers_ready = false;

    size_t cells() const { return x.size(); }
    // Sets tuple and distinct from the cells' own tuples (collected in that order).
    void indexTuples(const LargeArray<std::array<uint8_t, 8>>& tuples);
    size_t bytes() const;
    // Starts loading block b's cells (a block ahead of the one being read: its arrays sit
    // elsewhere when the view runs through the blocks in another order than they are stored).
    void prefetch(const Block& b) const {
        const size_t n = b.row_start[kBlockCells * kBlockCells];
        auto lines = [](const void* p, size_t bytes) {
            const char* c = static_cast<const char*>(p);
            for (size_t k = 0; k < bytes; k += 64) __builtin_prefetch(c + k);
        };
        lines(tuple.data() + b.first, n * sizeof(uint32_t));
        lines(x.data() + b.first, n);
        if (has_offset) lines(offset.data() + b.first, n * sizeof(float));
        if (has_normal) lines(normal.data() + 3 * size_t(b.first), 3 * n * sizeof(float));
    }
    // Whether every cell of block b faces away from view direction d: U.d <= 0 for every U of the
    // box, with a margin so that rounding never skips a block holding a front-facing cell.
    bool facesAway(const Block& b, const std::array<double, 3>& d) const;
};

}  // namespace isoplane

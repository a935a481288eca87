// SPDX-License-Identifier: BSD-3-Clause
// Min-max blocks for empty-space skipping (the "spatial data structure" the paper
// anticipates in section 6). The cells are grouped into blocks of kBlockCells^3; each block keeps
// the minimum and maximum of its voxels, including the voxels it shares with the next block, so a
// block holds a surface cell only if min <= iso < max. The structure depends on the volume alone:
// it is built once and serves every isovalue and view.
#pragma once

#include <array>
#include <cstddef>
#include <vector>

#include "common/huge_pages.h"

#include "formats/volume/volume.h"

namespace isoplane {

constexpr int kBlockCells = 8;

struct MinMaxBlocks {
    std::array<size_t, 3> cells{0, 0, 0};   // cells per axis: dims - 1 (0 when an axis has < 2 samples)
    std::array<size_t, 3> origin{0, 0, 0};  // the sample where block (0, 0, 0)'s first cell starts
    std::array<size_t, 3> blocks{0, 0, 0};  // ceil(cells / kBlockCells) per axis
    std::vector<double, HugePageAllocator<double>> min, max;  // per block, index bx + nbx*(by + nby*bz)
    double data_min = 0, data_max = 0;      // over the whole volume
    // Per block row (by, bz), index by + nby*bz: the least min and the greatest max of its blocks.
    // A row whose range leaves an isovalue out holds no straddling block, so a search for the
    // blocks of a new isovalue passes over it whole.
    std::vector<double> row_min, row_max;

    size_t count() const { return blocks[0] * blocks[1] * blocks[2]; }
    size_t index(size_t bx, size_t by, size_t bz) const { return bx + blocks[0] * (by + blocks[1] * bz); }
    // Whether block i can hold a cell with a vertex above iso and one at or below it.
    bool straddles(size_t i, double iso) const { return min[i] <= iso && iso < max[i]; }
    // Whether block row `row` can hold a straddling block (true when the rows' ranges are unknown).
    bool rowMayStraddle(size_t row, double iso) const {
        return row >= row_min.size() || (row_min[row] <= iso && iso < row_max[row]);
    }
};

// Reads every voxel once, on up to `threads` threads (the blocks are the same for every count).
// Throws isoplane::Error for a volume without samples.
MinMaxBlocks buildMinMaxBlocks(const Volume& volume, int threads = 1);
// The blocks of the cells [first, first + cells) per axis only (a part of a distributed volume);
// they must lie within the volume. Reads those cells' samples once.
MinMaxBlocks buildMinMaxBlocks(const Volume& volume, const std::array<size_t, 3>& first,
                               const std::array<size_t, 3>& cells, int threads = 1);

}  // namespace isoplane

// SPDX-License-Identifier: BSD-3-Clause
// Work order of the traversal: the front-to-back list of blocks to visit
// with each block's pixel rectangle, and the split of the image into bands for the threads.
#pragma once

#include <cstdint>
#include <vector>

#include "render/camera/camera.h"
#include "render/camera/projection_table.h"
#include "render/minmax_blocks.h"
#include "render/traversal.h"

namespace isoplane {

// The blocks that straddle one isovalue, in ascending (bz, by, bx) order, grouped by block row:
// the blocks of row (by, bz) are index[row_start[by + nby*bz] .. row_start[by + nby*bz + 1]).
// Depends on the isovalue only, so a renderer keeps it for every view of that isovalue.
struct StraddlingBlocks {
    double iso = 0;
    std::vector<uint32_t> bx;         // block x of each straddling block
    std::vector<uint32_t> row_start;  // nby*nbz + 1 offsets into bx
};
StraddlingBlocks findStraddling(const MinMaxBlocks& blocks, double iso);
// The blocks that straddle any of isos (a scene of several layers), in the same form; iso is the first.
StraddlingBlocks findStraddlingAny(const MinMaxBlocks& blocks, const std::vector<double>& isos);
// For each of visits, bit L set when the block straddles isos[L] (at most 32 isovalues).
std::vector<uint32_t> straddledLayers(const MinMaxBlocks& blocks, const std::vector<BlockVisit>& visits,
                                      const std::vector<double>& isos);

// The blocks in the camera's visibility order (visibilityOrder, render/camera/camera.h): every
// block, or only the straddling ones when straddling is given. A block's rectangle is the
// footprint of its cells (cellRangeFootprint). first_cell: the index, in the projection's volume,
// of the first cell of block (0, 0, 0) (not 0 for a part of a larger volume).
std::vector<BlockVisit> orderBlocks(const MinMaxBlocks& blocks, const CellProjection& projection,
                                    const GridOrder& order, const StraddlingBlocks* straddling,
                                    const std::array<size_t, 3>& first_cell = {0, 0, 0});

// Row boundaries b[0] = 0 < ... < b[n] = height of at most max_bands bands with about equal work,
// the work of a row being the number of block rectangles covering it.
std::vector<int> splitBands(const std::vector<BlockVisit>& visits, int height, int max_bands);

}  // namespace isoplane

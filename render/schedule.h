// Work order of the traversal (issue 5, items 1-3): the front-to-back list of blocks to visit
// with each block's pixel rectangle, and the split of the image into bands for the threads.
#pragma once

#include <vector>

#include "render/minmax_blocks.h"
#include "render/projection_table.h"
#include "render/traversal.h"

namespace isoplane {

// Every block in visibility order for view direction d (see traversal.h), or only the blocks that
// straddle iso when skip_empty is set. A block's rectangle holds every pixel of the K x K
// footprints of its cells: the marker is affine in the cell position, so its extremes are at the
// block's corner cells.
std::vector<BlockVisit> orderBlocks(const MinMaxBlocks& blocks, const CellProjection& projection,
                                    const std::array<double, 3>& d, bool skip_empty, double iso);

// Row boundaries b[0] = 0 < ... < b[n] = height of at most max_bands bands with about equal work,
// the work of a row being the number of block rectangles covering it.
std::vector<int> splitBands(const std::vector<BlockVisit>& visits, int height, int max_bands);

}  // namespace isoplane

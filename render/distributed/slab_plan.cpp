// SPDX-License-Identifier: BSD-3-Clause
// Slabs, their sample planes and their visibility order (slab_plan.h).
#include "render/distributed/slab_plan.h"

#include <algorithm>

#include "render/minmax_blocks.h"

namespace isoplane {

std::array<size_t, 2> slabCells(size_t cells_z, int rank, int parts) {
    const size_t blocks = (cells_z + kBlockCells - 1) / kBlockCells;
    const size_t b0 = blocks * size_t(rank) / size_t(parts), b1 = blocks * size_t(rank + 1) / size_t(parts);
    return {std::min(b0 * kBlockCells, cells_z), std::min(b1 * kBlockCells, cells_z)};
}

std::array<size_t, 2> slabSamples(std::array<size_t, 2> cells, size_t planes, bool central) {
    if (cells[0] >= cells[1]) return {0, 1};
    if (!central) return {cells[0], cells[1] + 1};
    return {cells[0] > 0 ? cells[0] - 1 : 0, std::min(cells[1] + 2, planes)};
}

std::vector<int> slabVisibilityOrder(const Camera& camera, int parts) {
    std::vector<int> order(size_t(parts > 0 ? parts : 0));
    for (int k = 0; k < parts; ++k) order[size_t(k)] = camera.d[2] >= 0 ? k : parts - 1 - k;
    return order;
}

}  // namespace isoplane

// SPDX-License-Identifier: BSD-3-Clause
// The reference's two-level walk along a ray: blocks of kBlockCells cells (GridDda, grid_dda.h),
// and in each block that may hold a surface the cells it crosses, front to back. Shared by the
// single-surface and the layered tracers, so that both visit the same cells in the same order with
// the same samples and ray intervals.
#pragma once

#include <algorithm>
#include <array>
#include <cstddef>

#include "formats/volume/volume.h"
#include "render/minmax_blocks.h"
#include "render/reference/grid_dda.h"
#include "render/reference/trilinear_tracer.h"

namespace isoplane {

// Walks the ray o + t d (index space) over [t0, t1] through the blocks for which
// keepBlock(block index) holds, calling visitCell(cell, v, tc, tc_exit) for each cell it crosses
// over a non-empty interval [tc, tc_exit]: cell the cell's index per axis, v its 8 samples (corner
// i at offset ((i >> 2) & 1, (i >> 1) & 1, i & 1)). A visit returning false ends the walk.
// Counts the blocks visited. Returns false when a visit ended the walk, true when the ray left.
template <class T, class KeepBlock, class VisitCell>
bool walkRayCells(const Volume& vol, const MinMaxBlocks& blocks, const std::array<double, 3>& o,
                  const std::array<double, 3>& d, double t0, double t1, KeepBlock&& keepBlock, VisitCell&& visitCell,
                  TraceCounters* counters) {
    const T* data = vol.as<T>();
    const size_t sy = vol.dims[0], sz = vol.dims[0] * vol.dims[1];
    const long block_lo[3] = {0, 0, 0};
    const long block_hi[3] = {long(blocks.blocks[0]) - 1, long(blocks.blocks[1]) - 1, long(blocks.blocks[2]) - 1};
    GridDda bdda;
    bdda.start(o, d, t0, kBlockCells, block_lo, block_hi);
    double tb = t0;
    while (true) {
        const double tb_exit = std::min(bdda.exitT(), t1);
        ++counters->blocks_visited;
        const size_t bi = blocks.index(size_t(bdda.cell[0]), size_t(bdda.cell[1]), size_t(bdda.cell[2]));
        if (tb_exit > tb && keepBlock(bi)) {
            long clo[3], chi[3];
            for (int a = 0; a < 3; ++a) {
                clo[a] = bdda.cell[a] * kBlockCells;
                chi[a] = std::min(clo[a] + kBlockCells, long(blocks.cells[a])) - 1;
            }
            GridDda cdda;
            cdda.start(o, d, tb, 1.0, clo, chi);
            double tc = tb;
            while (true) {
                const double tc_exit = std::min(cdda.exitT(), tb_exit);
                if (tc_exit > tc) {
                    const size_t base = size_t(cdda.cell[0]) + size_t(cdda.cell[1]) * sy + size_t(cdda.cell[2]) * sz;
                    double v[8];
                    for (int i = 0; i < 8; ++i)
                        v[i] = double(data[base + ((i >> 2) & 1) + ((i >> 1) & 1) * sy + (i & 1) * sz]);
                    if (!visitCell(cdda.cell, v, tc, tc_exit)) return false;
                }
                if (cdda.exitT() >= tb_exit || !cdda.advance()) break;
                tc = std::max(tc, tc_exit);
            }
        }
        if (bdda.exitT() >= t1 || !bdda.advance()) return true;
        tb = std::max(tb, tb_exit);
    }
}

}  // namespace isoplane

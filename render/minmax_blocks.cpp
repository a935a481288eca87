// SPDX-License-Identifier: BSD-3-Clause
// Builds the min-max blocks of minmax_blocks.h in one pass over the volume, one row of blocks at a
// time (see fillBlocks).
#include "render/minmax_blocks.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <type_traits>

#include "common/parallel.h"
#include "common/simd.h"

#include "runtime/isoplane.h"

namespace isoplane {
namespace {

// Quiet comparisons for floating-point samples: a NaN sample is ignored and raises nothing.
template <class T>
inline bool less(T a, T b) {
    if constexpr (std::is_floating_point<T>::value) return std::isless(a, b);
    else return a < b;
}

// Column-wise min and max of one more sample row: lo[x] = min(lo[x], row[x]), hi likewise.
template <class T>
void accumulateRow(const T* row, size_t n, T* lo, T* hi) {
    for (size_t x = 0; x < n; ++x) {
        lo[x] = less(row[x], lo[x]) ? row[x] : lo[x];
        hi[x] = less(hi[x], row[x]) ? row[x] : hi[x];
    }
}

// uint8, the common case of large volumes: 16 samples per instruction.
template <>
void accumulateRow<uint8_t>(const uint8_t* row, size_t n, uint8_t* lo, uint8_t* hi) {
    size_t x = 0;
    for (; x + 16 <= n; x += 16) {
        const simd::u8x16 v = simd::u8x16::load(row + x);
        simd::min(simd::u8x16::load(lo + x), v).store(lo + x);
        simd::max(simd::u8x16::load(hi + x), v).store(hi + x);
    }
    for (; x < n; ++x) {
        lo[x] = row[x] < lo[x] ? row[x] : lo[x];
        hi[x] = row[x] > hi[x] ? row[x] : hi[x];
    }
}

// For each row of blocks (by, bz): reduce the block row's (up to 9 x 9) sample rows column-wise
// first, with whole-row vector operations, then each block's 9 columns. A sample shared by two
// blocks is read once per block, so about (9/8)^2 reads per sample.
// The blocks of the cells mb.origin + [0, cells) of a volume of dims samples; an axis without
// cells still reads its one sample row. Each slice of blocks (one bz) is a task of its own: a
// block's min and max depend on its samples alone, and the volume's range is a min and max over
// the slices, so the result is the same for every thread count.
template <class T>
void fillBlocks(const T* data, const std::array<size_t, 3>& dims, MinMaxBlocks& mb, int threads) {
    const size_t X = dims[0], Y = dims[1];
    const size_t ox = mb.origin[0], oy = mb.origin[1], oz = mb.origin[2];
    const size_t sx = std::min(mb.cells[0] + 1, X - ox);  // samples per row read
    const size_t last_y = oy + std::min(mb.cells[1], Y - 1 - oy), last_z = oz + std::min(mb.cells[2], dims[2] - 1 - oz);
    const size_t nbx = mb.blocks[0];
    const int workers = taskWorkers(mb.blocks[2], threads);
    std::vector<std::vector<T>> lo_rows(static_cast<size_t>(workers), std::vector<T>(sx));
    std::vector<std::vector<T>> hi_rows = lo_rows;
    std::vector<double> slice_min(mb.blocks[2], HUGE_VAL), slice_max(mb.blocks[2], -HUGE_VAL);
    runTasks(mb.blocks[2], threads, [&](size_t bz, int worker) {
        std::vector<T>& lo = lo_rows[size_t(worker)];
        std::vector<T>& hi = hi_rows[size_t(worker)];
        double gmin = HUGE_VAL, gmax = -HUGE_VAL;
        const size_t z0 = oz + bz * kBlockCells, z1 = std::min(z0 + kBlockCells, last_z);
        for (size_t by = 0; by < mb.blocks[1]; ++by) {
            const size_t y0 = oy + by * kBlockCells, y1 = std::min(y0 + kBlockCells, last_y);
            std::fill(lo.begin(), lo.end(), std::numeric_limits<T>::max());
            std::fill(hi.begin(), hi.end(), std::numeric_limits<T>::lowest());
            for (size_t z = z0; z <= z1; ++z)
                for (size_t y = y0; y <= y1; ++y) accumulateRow(data + ox + X * (y + Y * z), sx, lo.data(), hi.data());
            const size_t base = mb.index(0, by, bz);
            double row_lo = HUGE_VAL, row_hi = -HUGE_VAL;
            for (size_t bx = 0; bx < nbx; ++bx) {
                const size_t x0 = bx * kBlockCells, x1 = std::min(x0 + kBlockCells, sx - 1);
                T l = lo[x0], h = hi[x0];
                for (size_t x = x0 + 1; x <= x1; ++x) {
                    l = less(lo[x], l) ? lo[x] : l;
                    h = less(h, hi[x]) ? hi[x] : h;
                }
                mb.min[base + bx] = double(l);
                mb.max[base + bx] = double(h);
                row_lo = std::min(row_lo, mb.min[base + bx]);
                row_hi = std::max(row_hi, mb.max[base + bx]);
            }
            mb.row_min[by + mb.blocks[1] * bz] = row_lo;
            mb.row_max[by + mb.blocks[1] * bz] = row_hi;
            gmin = std::min(gmin, row_lo);
            gmax = std::max(gmax, row_hi);
        }
        slice_min[bz] = gmin;
        slice_max[bz] = gmax;
    });
    mb.data_min = *std::min_element(slice_min.begin(), slice_min.end());
    mb.data_max = *std::max_element(slice_max.begin(), slice_max.end());
}

}  // namespace

MinMaxBlocks buildMinMaxBlocks(const Volume& volume, int threads) {
    std::array<size_t, 3> cells;
    for (int a = 0; a < 3; ++a) cells[a] = volume.dims[a] >= 2 ? volume.dims[a] - 1 : 0;
    return buildMinMaxBlocks(volume, {0, 0, 0}, cells, threads);
}

MinMaxBlocks buildMinMaxBlocks(const Volume& volume, const std::array<size_t, 3>& first,
                               const std::array<size_t, 3>& cells, int threads) {
    if (volume.voxelCount() == 0 || volume.data == nullptr)
        throw Error("The volume '" + volume.source + "' has no samples to render.");
    MinMaxBlocks mb;
    mb.origin = first;
    for (int a = 0; a < 3; ++a) {
        if (first[a] >= volume.dims[a] || (cells[a] > 0 && first[a] + cells[a] >= volume.dims[a]))
            throw Error("The cells to render lie outside the samples of '" + volume.source + "'.");
        mb.cells[a] = cells[a];
        mb.blocks[a] = (mb.cells[a] + kBlockCells - 1) / kBlockCells;
    }
    // A volume with a single-sample axis has no cells; its data range is still useful.
    std::array<size_t, 3> blocks_for_fill = mb.blocks;
    for (int a = 0; a < 3; ++a) mb.blocks[a] = std::max<size_t>(mb.blocks[a], 1);
    mb.min.assign(mb.count(), HUGE_VAL);
    mb.max.assign(mb.count(), -HUGE_VAL);
    mb.row_min.assign(mb.blocks[1] * mb.blocks[2], HUGE_VAL);
    mb.row_max.assign(mb.blocks[1] * mb.blocks[2], -HUGE_VAL);
    visitScalar(volume.type, [&](auto tag) {
        fillBlocks(volume.as<typename decltype(tag)::type>(), volume.dims, mb, threads);
    });
    if (blocks_for_fill != mb.blocks) {
        mb.blocks = blocks_for_fill;
        mb.min.clear();
        mb.max.clear();
        mb.row_min.clear();
        mb.row_max.clear();
    }
    return mb;
}

}  // namespace isoplane

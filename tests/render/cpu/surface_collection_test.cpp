// SPDX-License-Identifier: BSD-3-Clause
// The surface-cell collection (render/cpu/surface_collection.h, through collectSurfaceCells): what
// keys the kept cells (the block index, each block's rows, x within the block, the distinct
// tuples), checked against a count and quantization of the samples made here; and the limit on
// their number.
#include <catch2/catch.hpp>

#include <map>
#include <set>

#include "render/surface_cells.h"
#include "tests/render/cpu/cpu_scene.h"

using namespace isoplane;
using isoplane_test::CpuScene;
using isoplane_test::kBallLevel;

namespace {

// Every surface cell of the scene's volume with its quantized tuple, in (z, y, x) order.
std::map<std::array<size_t, 3>, std::array<uint8_t, 8>> surfaceCells(const CpuScene& scene) {
    std::map<std::array<size_t, 3>, std::array<uint8_t, 8>> cells;
    const size_t X = scene.volume.dims[0], Y = scene.volume.dims[1], Z = scene.volume.dims[2];
    const uint8_t* v = static_cast<const uint8_t*>(scene.volume.data);
    for (size_t z = 0; z + 1 < Z; ++z)
        for (size_t y = 0; y + 1 < Y; ++y)
            for (size_t x = 0; x + 1 < X; ++x) {
                uint8_t s[8];
                bool above = false, below = false;
                for (int k = 0; k < 8; ++k) {
                    s[k] = v[(x + (k >> 2 & 1)) + X * ((y + (k >> 1 & 1)) + Y * (z + (k & 1)))];
                    (s[k] > kBallLevel ? above : below) = true;
                }
                if (!(above && below)) continue;
                std::array<uint8_t, 8> q;
                quantizeCellU8(scene.cell_lut, s, q.data());
                cells[{z, y, x}] = q;
            }
    return cells;
}

}  // namespace

TEST_CASE("the collection keys each surface cell by block, row and x", "[cpu][surface_collection]") {
    CpuScene scene;
    SurfaceCells out;
    out.blocks_per_axis = scene.blocks.blocks;
    out.block_index.assign(scene.blocks.count(), -1);
    REQUIRE(collectSurfaceCells(scene.t, scene.image, 2, UINT64_MAX, out));
    const auto expected = surfaceCells(scene);
    REQUIRE(out.cells() == expected.size());
    const std::array<size_t, 3>& nb = scene.blocks.blocks;
    size_t found = 0;
    int32_t last_block = -1;
    for (size_t bz = 0; bz < nb[2]; ++bz)
        for (size_t by = 0; by < nb[1]; ++by)
            for (size_t bx = 0; bx < nb[0]; ++bx) {
                const int32_t k = out.block_index[scene.blocks.index(bx, by, bz)];
                if (k < 0) continue;
                CHECK(k == last_block + 1);  // stored in ascending (bz, by, bx)
                last_block = k;
                const SurfaceCells::Block& block = out.blocks[size_t(k)];
                CHECK(block.first == found);
                for (int row = 0; row < kBlockCells * kBlockCells; ++row) {
                    const size_t y = by * kBlockCells + size_t(row % kBlockCells), z = bz * kBlockCells + size_t(row / kBlockCells);
                    // A row is marked held exactly when it holds a cell: the views visit only those.
                    const bool held = block.rows_held[row / kBlockCells] >> (row % kBlockCells) & 1;
                    CHECK(held == (block.row_start[row + 1] > block.row_start[row]));
                    for (uint32_t c = block.first + block.row_start[row]; c < block.first + block.row_start[row + 1]; ++c) {
                        const size_t x = bx * kBlockCells + out.x[c];
                        const auto it = expected.find({z, y, x});
                        REQUIRE(it != expected.end());
                        CHECK(out.distinct[out.tuple[c]] == it->second);
                        if (c > block.first + block.row_start[row]) CHECK(out.x[c] > out.x[c - 1]);  // rising x
                        ++found;
                    }
                }
                CHECK(block.row_start[kBlockCells * kBlockCells] > 0);
            }
    CHECK(found == expected.size());
    CHECK(size_t(last_block + 1) == out.blocks.size());
    // The distinct tuples are distinct.
    std::set<std::array<uint8_t, 8>> distinct(out.distinct.begin(), out.distinct.end());
    CHECK(distinct.size() == out.distinct.size());
}

TEST_CASE("the collection refuses more cells than its limit and leaves its output", "[cpu][surface_collection]") {
    CpuScene scene;
    const size_t cells = scene.surfaceCellCount();
    SurfaceCells out;
    out.blocks_per_axis = scene.blocks.blocks;
    out.block_index.assign(scene.blocks.count(), -1);
    CHECK_FALSE(collectSurfaceCells(scene.t, scene.image, 2, cells - 1, out));
    CHECK(out.blocks.empty());
    CHECK(out.cells() == 0);
    CHECK(collectSurfaceCells(scene.t, scene.image, 2, cells, out));
    CHECK(out.cells() == cells);
}

TEST_CASE("the collection's block boxes hold their cells' U = N / S", "[cpu][surface_collection]") {
    CpuScene scene;
    SurfaceCells out;
    out.blocks_per_axis = scene.blocks.blocks;
    out.block_index.assign(scene.blocks.count(), -1);
    REQUIRE(collectSurfaceCells(scene.t, scene.image, 1, UINT64_MAX, out));
    for (const SurfaceCells::Block& block : out.blocks) {
        for (uint32_t c = block.first; c < block.first + block.row_start[kBlockCells * kBlockCells]; ++c) {
            const LookupResult found = scene.t.table->lookupFull(out.distinct[out.tuple[c]].data());
            for (int a = 0; a < 3; ++a) {
                CHECK(found.plane.normal[a] >= block.facing_lo[a]);
                CHECK(found.plane.normal[a] <= block.facing_hi[a]);
            }
        }
    }
}

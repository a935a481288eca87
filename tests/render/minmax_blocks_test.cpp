// SPDX-License-Identifier: BSD-3-Clause
// Min-max blocks (render/minmax_blocks.h): the skip test never drops a surface cell.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <random>
#include <vector>

#include "render/minmax_blocks.h"

using namespace isoplane;

TEST_CASE("a block straddles iso whenever one of its cells does") {
    const size_t X = 21, Y = 17, Z = 9;  // not multiples of the block size
    std::vector<uint8_t> v(X * Y * Z);
    std::mt19937 rng(3);
    for (auto& s : v) s = uint8_t(rng() % 4 == 0 ? rng() % 256 : 100);
    Volume vol;
    vol.dims = {X, Y, Z};
    vol.type = ScalarType::UInt8;
    vol.data = v.data();
    const MinMaxBlocks mb = buildMinMaxBlocks(vol);
    CHECK(mb.blocks[0] == 3);
    CHECK(mb.blocks[1] == 2);
    CHECK(mb.blocks[2] == 1);
    for (double iso : {50.5, 99.0, 100.0, 180.0}) {
        size_t straddling_cells = 0, missed = 0;
        for (size_t z = 0; z + 1 < Z; ++z)
            for (size_t y = 0; y + 1 < Y; ++y)
                for (size_t x = 0; x + 1 < X; ++x) {
                    int above = 0;
                    for (int i = 0; i < 8; ++i)
                        above += v[(x + ((i >> 2) & 1)) + X * ((y + ((i >> 1) & 1)) + Y * (z + (i & 1)))] > iso;
                    if (above == 0 || above == 8) continue;
                    ++straddling_cells;
                    missed += !mb.straddles(mb.index(x / kBlockCells, y / kBlockCells, z / kBlockCells), iso);
                }
        CHECK(straddling_cells > 0);
        CHECK(missed == 0);
    }
    CHECK(mb.data_min == 0.0 + *std::min_element(v.begin(), v.end()));
    CHECK(mb.data_max == 0.0 + *std::max_element(v.begin(), v.end()));
}

TEST_CASE("a uniform block does not straddle") {
    std::vector<float> v(10 * 10 * 10, 2.5f);
    v[999] = 7.0f;  // only the last corner block sees it
    Volume vol;
    vol.dims = {10, 10, 10};
    vol.type = ScalarType::Float32;
    vol.data = v.data();
    const MinMaxBlocks mb = buildMinMaxBlocks(vol);
    CHECK_FALSE(mb.straddles(mb.index(0, 0, 0), 3.0));
    CHECK(mb.straddles(mb.index(1, 1, 1), 3.0));
    CHECK_FALSE(mb.straddles(mb.index(1, 1, 1), 2.5 - 1e-9));
}

TEST_CASE("NaN samples are ignored by the blocks") {
    std::vector<float> v(9 * 9 * 9, 1.0f);
    v[0] = std::nanf("");
    v[40] = 5.0f;
    Volume vol;
    vol.dims = {9, 9, 9};
    vol.type = ScalarType::Float32;
    vol.data = v.data();
    const MinMaxBlocks mb = buildMinMaxBlocks(vol);
    CHECK(mb.min[0] == 1.0);
    CHECK(mb.max[0] == 5.0);
    CHECK(mb.straddles(0, 2.0));
}

TEST_CASE("the blocks are the same for every thread count") {
    const size_t X = 37, Y = 29, Z = 45;  // 6 slices of blocks, the last one partial
    std::vector<int16_t> v(X * Y * Z);
    std::mt19937 rng(11);
    for (auto& s : v) s = int16_t(int(rng() % 4001) - 2000);
    Volume vol;
    vol.dims = {X, Y, Z};
    vol.type = ScalarType::Int16;
    vol.data = v.data();
    const MinMaxBlocks one = buildMinMaxBlocks(vol, 1);
    REQUIRE(one.blocks[2] == 6);
    for (int threads : {2, 3, 8}) {
        const MinMaxBlocks many = buildMinMaxBlocks(vol, threads);
        CHECK(many.min == one.min);
        CHECK(many.max == one.max);
        CHECK(many.data_min == one.data_min);
        CHECK(many.data_max == one.data_max);
    }
    const MinMaxBlocks part = buildMinMaxBlocks(vol, {8, 0, 16}, {16, 28, 24}, 3);
    const MinMaxBlocks part_one = buildMinMaxBlocks(vol, {8, 0, 16}, {16, 28, 24}, 1);
    CHECK(part.min == part_one.min);
    CHECK(part.max == part_one.max);
    CHECK(part.data_min == part_one.data_min);
}

TEST_CASE("a block row's range is the range of its blocks, the same for every thread count") {
    const size_t X = 37, Y = 29, Z = 26;  // rows of 5 blocks, 4 x 4 rows
    std::vector<uint16_t> v(X * Y * Z, 500);
    std::mt19937 rng(11);
    for (int k = 0; k < 40; ++k) v[rng() % v.size()] = uint16_t(rng() % 1000);
    Volume vol;
    vol.dims = {X, Y, Z};
    vol.type = ScalarType::UInt16;
    vol.data = v.data();
    const MinMaxBlocks one = buildMinMaxBlocks(vol, 1);
    const MinMaxBlocks two = buildMinMaxBlocks(vol, 2);
    const size_t nbx = one.blocks[0], rows = one.blocks[1] * one.blocks[2];
    REQUIRE(one.row_min.size() == rows);
    REQUIRE(one.row_max.size() == rows);
    size_t uniform_rows = 0;
    for (size_t row = 0; row < rows; ++row) {
        const auto lo = std::min_element(one.min.begin() + std::ptrdiff_t(nbx * row), one.min.begin() + std::ptrdiff_t(nbx * (row + 1)));
        const auto hi = std::max_element(one.max.begin() + std::ptrdiff_t(nbx * row), one.max.begin() + std::ptrdiff_t(nbx * (row + 1)));
        CHECK(one.row_min[row] == *lo);
        CHECK(one.row_max[row] == *hi);
        uniform_rows += one.row_min[row] == 500.0 && one.row_max[row] == 500.0;
        CHECK_FALSE(one.rowMayStraddle(row, one.row_max[row]));  // iso < max fails at the max
        CHECK(one.rowMayStraddle(row, one.row_min[row]) == (one.row_min[row] < one.row_max[row]));
    }
    CHECK(uniform_rows > 0);  // some rows are passed over whole
    CHECK(one.row_min == two.row_min);
    CHECK(one.row_max == two.row_max);
}

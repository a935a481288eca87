// SPDX-License-Identifier: BSD-3-Clause
// A block's surface cells from its samples (render/cpu/block_above.h): the rows' above-bits
// against their definition, and the cell rows against rowCells.
#include <catch2/catch.hpp>

#include <cmath>
#include <limits>
#include <random>
#include <vector>

#include "render/cpu/block_above.h"

using namespace isoplane;

namespace {

// rowAbove of 16-bit rows against its definition, a sample above iso as a double, for rows of
// every length a block reads, isovalues on, between and beyond the samples, and rows that end
// within eight samples of the volume's end.
template <class T>
void checkSixteenBitRows() {
    std::vector<T> samples(64);
    uint32_t state = 12345;
    for (T& v : samples) {
        state = state * 1664525u + 1013904223u;
        v = T(state >> 16);
    }
    samples[3] = std::numeric_limits<T>::min(), samples[4] = std::numeric_limits<T>::max();
    samples[5] = T(100), samples[6] = T(101);
    const T* end = samples.data() + samples.size();
    Traversal t;
    const double lo = double(std::numeric_limits<T>::min()), hi = double(std::numeric_limits<T>::max());
    for (double iso : {100.0, 100.5, 99.999, -0.5, 0.0, lo, lo - 0.5, lo + 0.5, hi, hi - 0.5, hi + 3.0, -1e9, 1e9,
                       std::nan(""), double(samples[10]), double(samples[10]) - 0.25}) {
        t.iso = iso;
        for (size_t first = 0; first + 1 < samples.size(); ++first)
            for (int count = 1; count <= 9 && first + size_t(count) <= samples.size(); ++count) {
                uint32_t expected = 0;
                for (int i = 0; i < count; ++i) expected |= uint32_t(std::isgreater(double(samples[first + size_t(i)]), iso)) << i;
                INFO("iso " << iso << " first " << first << " count " << count);
                REQUIRE(rowAbove(t, samples.data() + first, count, end) == expected);
                // The block scan's form for rows with nine samples before the end.
                const SixteenBitLevel level = sixteenBitLevel<T>(iso);
                if (level.all || level.none || first + 9 > samples.size()) continue;
                const uint32_t keep = (1u << count) - 1;
                REQUIRE(aboveBits16Nine(samples.data() + first, simd::i16x8::splat(level.lane), keep) == expected);
            }
    }
}

}  // namespace

TEST_CASE("16-bit rows' above-bits are those of the samples against iso", "[cpu][block_above]") {
    checkSixteenBitRows<int16_t>();
    checkSixteenBitRows<uint16_t>();
}

TEST_CASE("a block's cell rows are rowCells' masks, and its row bits the rows holding a cell", "[cpu][block_above]") {
    std::mt19937 rng(7);
    for (int trial = 0; trial < 2000; ++trial) {
        const int nx = 1 + int(rng() % 8), ny = 1 + int(rng() % 8), nz = 1 + int(rng() % 8);
        BlockAbove above;
        // Sparse, dense and mixed rows, so that empty and full rows both occur.
        const uint32_t density = rng() % 3;
        for (auto& plane : above)
            for (uint32_t& bits : plane) {
                const uint32_t r = rng() & 0x1ffu;
                bits = density == 0 ? (r & rng() & rng()) : density == 1 ? (r | rng()) & 0x1ffu : r;
            }
        BlockCells cells;
        blockCells(above, nx, ny, nz, cells);
        for (int lz = 0; lz < nz; ++lz) {
            uint32_t rows = 0;
            for (int ly = 0; ly < ny; ++ly) {
                const uint32_t mask = rowCells(above, ly, lz, nx);
                INFO("trial " << trial << " row " << ly << " layer " << lz);
                REQUIRE(uint32_t(cells.row[lz][ly]) == mask);
                rows |= uint32_t(mask != 0) << ly;
            }
            REQUIRE(uint32_t(cells.rows[lz]) == rows);
        }
    }
}

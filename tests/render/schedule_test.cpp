// SPDX-License-Identifier: BSD-3-Clause
// The straddling blocks of an isovalue (render/schedule.h, findStraddling): exactly the blocks
// whose range holds it, row by row in ascending bx, whichever rows are passed over whole.
#include <catch2/catch.hpp>

#include <cmath>
#include <random>
#include <vector>

#include "render/minmax_blocks.h"
#include "render/schedule.h"

using namespace isoplane;

namespace {

// The blocks that straddle iso, tested one by one.
StraddlingBlocks everyBlockTested(const MinMaxBlocks& mb, double iso) {
    StraddlingBlocks out;
    out.iso = iso;
    out.row_start.push_back(0);
    for (size_t row = 0; row < mb.blocks[1] * mb.blocks[2]; ++row) {
        for (size_t bx = 0; bx < mb.blocks[0]; ++bx)
            if (mb.straddles(bx + mb.blocks[0] * row, iso)) out.bx.push_back(uint32_t(bx));
        out.row_start.push_back(uint32_t(out.bx.size()));
    }
    return out;
}

}  // namespace

TEST_CASE("findStraddling gives every straddling block and no other, in row order") {
    const size_t X = 70, Y = 45, Z = 33;
    std::vector<float> v(X * Y * Z);
    std::mt19937 rng(5);
    // A ball of rising values in a flat background, a few spikes and NaNs: rows of every kind.
    for (size_t z = 0; z < Z; ++z)
        for (size_t y = 0; y < Y; ++y)
            for (size_t x = 0; x < X; ++x) {
                const double r = std::sqrt(double((x - 30) * (x - 30) + (y - 20) * (y - 20) + (z - 15) * (z - 15)));
                v[x + X * (y + Y * z)] = r < 14 ? float(14 - r) : 0.0f;
            }
    for (int k = 0; k < 30; ++k) v[rng() % v.size()] = float(rng() % 20);
    for (int k = 0; k < 30; ++k) v[rng() % v.size()] = std::nanf("");
    Volume vol;
    vol.dims = {X, Y, Z};
    vol.type = ScalarType::Float32;
    vol.data = v.data();
    const MinMaxBlocks mb = buildMinMaxBlocks(vol, 2);
    size_t nonempty = 0;
    for (double iso : {-1.0, 0.0, 0.5, 3.0, 7.25, 13.9, 19.0, 25.0}) {
        const StraddlingBlocks fast = findStraddling(mb, iso);
        const StraddlingBlocks slow = everyBlockTested(mb, iso);
        CHECK(fast.iso == iso);
        CHECK(fast.bx == slow.bx);
        CHECK(fast.row_start == slow.row_start);
        nonempty += !slow.bx.empty();
    }
    CHECK(nonempty >= 5);
}

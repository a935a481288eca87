// SPDX-License-Identifier: BSD-3-Clause
// A block's cut rows (render/cutaway_rows.h): every cell's verdict is the one the per-cell box
// test gives (cellRangeSide), for blocks inside, across and beyond the region, with crop faces,
// an axis-aligned and an oblique plane; without a region every cell is kept and none is cut.
#include <catch2/catch.hpp>

#include <algorithm>
#include <array>

#include "render/cutaway_rows.h"
#include "tests/render/cut_scenes.h"

using namespace isoplane;

namespace {

// The verdict the cut rows give cell (x, y, z) of their block: Outside for a dropped row or cell.
BoxSide rowsVerdict(const CutRows& rows, int x, int y, int z) {
    CutRow row;
    if (!rows.row(y, z, row) || !(row.kept >> x & 1)) return BoxSide::Outside;
    return rows.cell(row, x, y, z);
}

// Checks every cell of the volume's blocks of side `side` against cellRangeSide; returns how many
// cells had each verdict and how many blocks were crossed.
std::array<int, 4> checkBlocks(const KeptRegion& r, size_t n, int side) {
    std::array<int, 4> seen{0, 0, 0, 0};
    for (size_t bz = 0; bz < n; bz += size_t(side))
        for (size_t by = 0; by < n; by += size_t(side))
            for (size_t bx = 0; bx < n; bx += size_t(side)) {
                const size_t first[3] = {bx, by, bz};
                int count[3];
                for (int a = 0; a < 3; ++a) count[a] = int(std::min(size_t(side), n - 1 - first[a]));
                CutRows rows;
                rows.plan(&r, first, count);
                seen[3] += rows.crossed();
                for (int z = 0; z < count[2]; ++z)
                    for (int y = 0; y < count[1]; ++y)
                        for (int x = 0; x < count[0]; ++x) {
                            const size_t cell[3] = {bx + size_t(x), by + size_t(y), bz + size_t(z)};
                            const int one[3] = {1, 1, 1};
                            const BoxSide want = cellRangeSide(r, cell, one);
                            REQUIRE(rowsVerdict(rows, x, y, z) == want);
                            // A block that is not crossed holds no cell but Inside ones.
                            if (!rows.crossed()) REQUIRE(want == BoxSide::Inside);
                            ++seen[size_t(want)];
                        }
            }
    return seen;
}

}  // namespace

TEST_CASE("cutaway_rows: every cell's verdict is the per-cell box test's") {
    const size_t n = 49;  // 48 cells per axis: blocks of 8 and of 7 (a last short one)
    SECTION("a crop and two planes, one along an axis, one oblique") {
        Cutaway cut = crop(3, 20.5, 7.9375, 40, 0, 33);
        cut.planes = {{1, 0, 0, 30}, {0.6, -0.5, 0.62, 9}};
        const KeptRegion r = makeKeptRegion(cut, {n, n, n}, {1, 1.5, 0.75});
        REQUIRE(r.cuts.size() == 7);
        for (int side : {8, 7}) {
            const std::array<int, 4> seen = checkBlocks(r, n, side);
            CHECK(seen[0] > 0);  // inside
            CHECK(seen[1] > 0);  // cut
            CHECK(seen[2] > 0);  // outside
            CHECK(seen[3] > 0);  // crossed blocks
        }
    }
    SECTION("a crop on integer sample planes") {
        const KeptRegion r = makeKeptRegion(crop(0, 23, 24, 48, 0, 23), {n, n, n}, {1, 1, 1});
        const std::array<int, 4> seen = checkBlocks(r, n, 8);
        CHECK(seen[1] > 0);
        CHECK(seen[2] > 0);
    }
    SECTION("an oblique plane only") {
        Cutaway cut;
        cut.planes = {{0.3, 0.9, -0.2, 12}};
        const KeptRegion r = makeKeptRegion(cut, {n, n, n}, {1, 1, 1});
        const std::array<int, 4> seen = checkBlocks(r, n, 8);
        CHECK(seen[0] > 0);
        CHECK(seen[1] > 0);
        CHECK(seen[2] > 0);
    }
}

TEST_CASE("cutaway_rows: without a region every cell is kept and none is cut") {
    const size_t first[3] = {8, 16, 24};
    const int count[3] = {8, 8, 8};
    CutRows rows;
    rows.plan(nullptr, first, count);
    CHECK_FALSE(rows.crossed());
    for (int z = 0; z < 8; ++z)
        for (int y = 0; y < 8; ++y)
            for (int x = 0; x < 8; ++x) REQUIRE(rowsVerdict(rows, x, y, z) == BoxSide::Inside);
    // A plan for a crossed block, then one without a region, forgets the first.
    const KeptRegion r = makeKeptRegion(crop(0, 12, 0, 40, 0, 40), {49, 49, 49}, {1, 1, 1});
    rows.plan(&r, first, count);
    CHECK(rows.crossed());
    CHECK(rowsVerdict(rows, 7, 0, 0) == BoxSide::Outside);
    rows.plan(nullptr, first, count);
    CHECK(rowsVerdict(rows, 7, 0, 0) == BoxSide::Inside);
}

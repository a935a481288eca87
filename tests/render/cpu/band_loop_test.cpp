// SPDX-License-Identifier: BSD-3-Clause
// The band loop (render/cpu/band_loop.h, through traverseBand): its occlusion skipping and its
// split into bands leave the image unchanged bit for bit, each surface cell is counted by exactly
// one band, and skipping does skip.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cstring>

#include "render/cpu/band_loop.h"
#include "tests/render/cpu/cpu_scene.h"
#include "tests/render/same_image.h"

using namespace isoplane;
using isoplane_test::CpuScene;

namespace {

}  // namespace

TEST_CASE("occlusion skipping leaves the band's image unchanged", "[cpu][band_loop]") {
    CpuScene plain, skipping;
    skipping.useOcclusion();
    BandCounters a, b;
    traverseBand(plain.t, 0, plain.t.height, plain.image, a);
    traverseBand(skipping.t, 0, skipping.t.height, skipping.image, b);
    CHECK(alphaSum(plain.image) > 100);
    CHECK(sameImage(plain.image, skipping.image));
    CHECK(a.surface_cells == plain.surfaceCellCount());
    CHECK(b.surface_cells == a.surface_cells);
    CHECK(a.blocks_occluded + a.cells_occluded == 0);
    CHECK(b.blocks_occluded + b.cells_occluded > 0);  // the ball's back is hidden
    CHECK(b.cells_composited <= a.cells_composited);
}

TEST_CASE("bands draw the image of one band and count each cell once", "[cpu][band_loop]") {
    CpuScene whole, split;
    whole.useOcclusion();
    split.useOcclusion();
    BandCounters all;
    traverseBand(whole.t, 0, whole.t.height, whole.image, all);
    // Bands of two rows: every block's first row is the first or last row of a band.
    const int h = split.t.height;
    BandCounters sum;
    for (int lo = 0; lo < h; lo += 2) {
        BandCounters c;
        traverseBand(split.t, lo, std::min(lo + 2, h), split.image, c);
        sum.surface_cells += c.surface_cells;
        sum.cells_visited += c.cells_visited;
        sum.blocks_visited += c.blocks_visited;
    }
    CHECK(sameImage(whole.image, split.image));
    CHECK(sum.surface_cells == all.surface_cells);
    CHECK(sum.cells_visited == all.cells_visited);
    CHECK(sum.blocks_visited == all.blocks_visited);
}

TEST_CASE("a band loop draws only its own rows", "[cpu][band_loop]") {
    CpuScene scene;
    const int h = scene.t.height, lo = h / 3, hi = 2 * h / 3;
    BandCounters c;
    BandLoop<uint8_t, true, AddOperator, VolumeScanSource<uint8_t, true, AddOperator>>(scene.t, lo, hi,
                                                                                          scene.image, c, nullptr)
        .run();
    double inside = 0, outside = 0;
    for (int y = 0; y < h; ++y)
        for (int x = 0; x < scene.image.width; ++x) (y >= lo && y < hi ? inside : outside) += scene.image.pixel(x, y)[3];
    CHECK(inside > 10);
    CHECK(outside == 0);
}

// SPDX-License-Identifier: BSD-3-Clause
// The kept cells (render/cpu/kept_cells.h), a cell source: the same cells, in the same order, at
// the same pixels and with the same tuples and intensity slots as the volume scan gives, for
// views of every sign pattern; a block without kept cells gives none.
#include <catch2/catch.hpp>

#include "render/cpu/kept_cells.h"
#include "render/cpu/volume_scan.h"
#include "tests/render/cpu/cpu_scene.h"

using namespace isoplane;
using isoplane_test::CpuScene;

namespace {

// Collects scene's surface cells into cells and makes the traversal read them.
void keepCells(CpuScene& scene, SurfaceCells& cells, std::vector<IntensityTable::Slot*>& slots) {
    cells.blocks_per_axis = scene.blocks.blocks;
    cells.block_index.assign(scene.blocks.count(), -1);
    REQUIRE(collectSurfaceCells(scene.t, scene.image, 2, UINT64_MAX, cells));
    scene.t.surface_cells = &cells;
    BandCounters counters;
    prepareSurfaceEntries(scene.t, scene.image, 2, slots, counters);
}

// Both sources' cells of every block, compared cell by cell; returns the number of cells.
size_t compareSources(CpuScene& scene) {
    Traversal& t = scene.t;
    BandCounters counters;
    const BandContext ctx(t, 0, t.height, scene.image, counters, nullptr);
    VolumeScanSource<uint8_t, true, AddOperator> scan(ctx);
    KeptCellSource<uint8_t, AddOperator> kept(ctx);
    std::vector<CellWork> a(kWorkCells), b(kWorkCells);
    const SeparateSamples separate = separateSamples(t.values_type);
    const uint8_t* data = static_cast<const uint8_t*>(t.data);
    ScanCounts ca, cb;
    size_t cells = 0;
    for (size_t visit = 0; visit < t.blocks.size(); ++visit) {
        scan.advance(visit);
        kept.advance(visit);
        const int na = scan.gather(makeBlockScan(ctx, data, separate, a.data(), t.blocks[visit]), ca);
        const int nb = kept.gather(makeBlockScan(ctx, data, separate, b.data(), t.blocks[visit]), cb);
        REQUIRE(na == nb);
        for (int k = 0; k < na; ++k) {
            const CellWork &x = a[size_t(k)], &y = b[size_t(k)];
            CHECK(x.fu == y.fu);
            CHECK(x.fv == y.fv);
            CHECK(x.sx == y.sx);
            CHECK(x.sy == y.sy);
            CHECK(x.own == y.own);
            CHECK(std::equal(x.q, x.q + 8, y.q));
            CHECK(x.slot == y.slot);
        }
        cells += size_t(na);
    }
    CHECK(ca.surface_cells == cb.surface_cells);
    return cells;
}

}  // namespace

TEST_CASE("the kept cells give the volume scan's cells in its order", "[cpu][kept_cells]") {
    for (double az : {30.0, 120.0, 210.0, 300.0})
        for (double el : {25.0, -25.0}) {
            ViewSpec view;
            view.azimuth_deg = az, view.elevation_deg = el;
            CpuScene scene(view);
            SurfaceCells cells;
            std::vector<IntensityTable::Slot*> slots;
            keepCells(scene, cells, slots);
            const size_t n = compareSources(scene);
            CHECK(n == scene.surfaceCellCount());
            CHECK(n == cells.cells());
        }
}

TEST_CASE("cells kept for one view serve another", "[cpu][kept_cells]") {
    ViewSpec first;
    first.azimuth_deg = 30, first.elevation_deg = 25;
    CpuScene collector(first);
    SurfaceCells cells;
    std::vector<IntensityTable::Slot*> unused;
    keepCells(collector, cells, unused);
    ViewSpec second;
    second.azimuth_deg = 250, second.elevation_deg = -40;
    CpuScene scene(second);
    scene.t.surface_cells = &cells;
    std::vector<IntensityTable::Slot*> slots;
    BandCounters counters;
    prepareSurfaceEntries(scene.t, scene.image, 1, slots, counters);
    CHECK(compareSources(scene) == scene.surfaceCellCount());
}

TEST_CASE("a block without kept cells gives none", "[cpu][kept_cells]") {
    CpuScene scene;
    SurfaceCells cells;
    std::vector<IntensityTable::Slot*> slots;
    keepCells(scene, cells, slots);
    size_t empty_blocks = 0;
    for (const BlockVisit& b : scene.t.blocks) {
        const SurfaceCells::Block* kept = keptBlock(cells, b);
        const size_t index = scene.blocks.index(b.bx, b.by, b.bz);
        CHECK((kept == nullptr) == (cells.block_index[index] < 0));
        empty_blocks += kept == nullptr;
    }
    CHECK(empty_blocks > 0);
    CHECK(empty_blocks < scene.t.blocks.size());
}

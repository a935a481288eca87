// SPDX-License-Identifier: BSD-3-Clause
// The kept cells (render/cpu/kept_cells.h), a cell source: the same cells, in the same order, at
// the same pixels and with the same tuples and intensity slots as the volume scan gives, for
// views of every sign pattern; a block without kept cells gives none. A perspective frame reads
// each box's part of its block's kept cells: every view of a perspective turntable, the eye
// outside, near and inside the volume, has the bits of the same view scanned afresh.
#include <catch2/catch.hpp>

#include <array>
#include <string>
#include <vector>

#include "formats/volume/builtin.h"
#include "render/cpu/kept_cells.h"
#include "render/cpu/volume_scan.h"
#include "render/renderer.h"
#include "tests/render/cpu/cpu_scene.h"
#include "tests/render/kept_round_trip.h"
#include "tests/render/same_image.h"
#include "tests/render/test_tables.h"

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

namespace {

// View k of a perspective turntable around the volume's centre c at distance r (the eye inside
// the volume when r is small), 96 x 96 pixels.
RenderOptions perspectiveTurn(int k, double r, NormalSource normals, int threads, bool occlusion) {
    RenderOptions o;
    o.iso = 127.5;
    o.threads = threads;
    o.occlusion = occlusion;
    o.normals = normals;
    o.view.perspective = true;
    const double c = 23.5, angle = 0.7 + 1.1 * k;
    o.view.eye = {c + r * std::cos(angle), c + r * std::sin(angle), c + 0.4 * r * std::sin(2.0 * angle)};
    o.view.look_at = {c, c, c + 0.2 * k};
    o.view.fov_deg = 50;
    o.view.width = o.view.height = 96;
    return o;
}

// The views of a perspective turntable drawn by a renderer keeping the surface cells, each
// against a renderer scanning the volume: the same bits and counts; returns the kept statistics.
std::vector<std::string> checkPerspectiveKept(const Volume& vol, double r, NormalSource normals, int threads,
                                               bool occlusion) {
    Renderer kept(vol), scanned(vol);
    std::vector<std::string> status;
    for (int k = 0; k < 4; ++k) {
        INFO("view " << k << ", distance " << r << ", normals " << int(normals) << ", threads " << threads
                     << ", occlusion " << occlusion);
        RenderOptions o = perspectiveTurn(k, r, normals, threads, occlusion);
        RenderOptions keep = o;
        keep.keep_surface_cells = true;
        RenderStats st, scan_st;
        const Image a = kept.render(testTable(), keep, &st);
        const Image b = scanned.render(testTable(), o, &scan_st);
        CHECK(sameImage(a, b));
        CHECK(st.cells_composited == scan_st.cells_composited);
        CHECK(st.surface_cells == scan_st.surface_cells);
        CHECK(st.cells_composited > 100);
        CHECK(std::string(scan_st.surface_cells_kept) == "off");
        status.push_back(st.surface_cells_kept);
    }
    return status;
}

}  // namespace

TEST_CASE("perspective frames read the kept cells with the bits of the volume scan", "[cpu][kept_cells][perspective]") {
    const Volume vol = makeSphereVolume(48);
    // Far, near the surface (magnified cells), and inside the sphere (the planes' back sides).
    for (double r : {90.0, 40.0, 6.0})
        for (NormalSource normals : {NormalSource::Table, NormalSource::Gradient, NormalSource::Central}) {
            const std::vector<std::string> status = checkPerspectiveKept(vol, r, normals, 2, true);
            CHECK(status.front() == "built");
            for (size_t k = 1; k < status.size(); ++k) CHECK(status[k] == "reused");
        }
    checkPerspectiveKept(vol, 40.0, NormalSource::Gradient, 1, true);
    checkPerspectiveKept(vol, 6.0, NormalSource::Table, 3, false);
}

TEST_CASE("perspective frames read float samples' kept cells as the scan reads them", "[cpu][kept_cells][perspective]") {
    const Volume u8 = makeSphereVolume(40);
    std::vector<float> samples(u8.dims[0] * u8.dims[1] * u8.dims[2]);
    const uint8_t* p = static_cast<const uint8_t*>(u8.data);
    for (size_t i = 0; i < samples.size(); ++i) samples[i] = float(p[i]) + 0.25f * float(i % 3);
    Volume f = u8;
    f.type = ScalarType::Float32;
    f.data = samples.data();
    checkPerspectiveKept(f, 5.0, NormalSource::Central, 2, true);
    checkPerspectiveKept(f, 35.0, NormalSource::Gradient, 2, true);
}

TEST_CASE("cells kept by an orthographic view serve a perspective one, and back", "[cpu][kept_cells][perspective]") {
    const Volume vol = makeSphereVolume(48);
    RenderOptions ortho;
    ortho.iso = 127.5;
    ortho.threads = 2;
    ortho.normals = NormalSource::Gradient;
    ortho.view.azimuth_deg = 30, ortho.view.elevation_deg = 20;
    checkKeptCellsServeBoth(vol, ortho, perspectiveTurn(1, 6.0, NormalSource::Gradient, 2, true));
}

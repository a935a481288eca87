// SPDX-License-Identifier: BSD-3-Clause
// Cut-aways read the kept surface cells (render/cpu/kept_cells.h): the surface cells do not depend
// on the cut, so a turntable of a cut scene collects them once and every view, clip or crop,
// capped or not, is the bits of the same view scanned afresh; the cells kept by an uncut frame
// serve a cut one, and back.
#include <catch2/catch.hpp>

#include <cstdint>
#include <string>
#include <vector>

#include "formats/volume/builtin.h"
#include "render/renderer.h"
#include "tests/render/cut_scenes.h"
#include "tests/render/kept_round_trip.h"
#include "tests/render/same_image.h"
#include "tests/render/test_tables.h"

using namespace isoplane;

namespace {

// View k of a turntable of the cut scene, 96 x 96 pixels.
RenderOptions cutTurn(const Cutaway& cut, int k, NormalSource normals, int threads) {
    RenderOptions o;
    o.iso = kSphereLevel;
    o.composite = CompositeMode::Coverage;
    o.normals = normals;
    o.threads = threads;
    o.cut = cut;
    o.view.azimuth_deg = 20 + 67 * k;
    o.view.elevation_deg = k % 2 ? -30 : 25;
    o.view.width = o.view.height = 96;
    return o;
}

// The views of a turntable drawn by a renderer keeping the surface cells, each against one
// scanning the volume: the same bits and counts. Returns the kept statistics.
std::vector<std::string> checkCutKept(const Volume& vol, const Cutaway& cut, NormalSource normals, int threads) {
    Renderer kept(vol), scanned(vol);
    std::vector<std::string> status;
    uint64_t composited = 0;
    for (int k = 0; k < 5; ++k) {
        INFO("view " << k << ", cap " << cut.cap << ", normals " << int(normals) << ", threads " << threads);
        const RenderOptions o = cutTurn(cut, k, normals, threads);
        RenderOptions keep = o;
        keep.keep_surface_cells = true;
        RenderStats st, scan_st;
        const Image a = kept.render(testTable(), keep, &st);
        const Image b = scanned.render(testTable(), o, &scan_st);
        CHECK(sameImage(a, b));
        CHECK(st.cells_composited == scan_st.cells_composited);
        CHECK(st.cells_cut == scan_st.cells_cut);
        CHECK(st.cells_inside == scan_st.cells_inside);
        // The kept cells skip a block whose cells all face away without counting them, unless
        // the cut exposes the inside, where its back sides may show.
        CHECK(st.surface_cells <= scan_st.surface_cells);
        composited += st.cells_composited;
        CHECK(st.blocks_cut_away == scan_st.blocks_cut_away);
        CHECK(std::string(scan_st.surface_cells_kept) == "off");
        status.push_back(st.surface_cells_kept);
    }
    CHECK(composited > 1000);
    return status;
}

void checkTurntable(const Volume& vol, const Cutaway& cut, NormalSource normals, int threads) {
    const std::vector<std::string> status = checkCutKept(vol, cut, normals, threads);
    CHECK(status.front() == "built");
    for (size_t k = 1; k < status.size(); ++k) CHECK(status[k] == "reused");
}

}  // namespace

TEST_CASE("cutaway kept: crop turntables read the kept cells with the bits of the volume scan") {
    const Volume vol = makeSphereVolume(48);
    for (bool cap : {false, true})
        for (NormalSource normals : {NormalSource::Table, NormalSource::Gradient, NormalSource::Central}) {
            Cutaway cut = crop(3, 30.5, 10, 44, 0, 27);
            cut.cap = cap;
            checkTurntable(vol, cut, normals, 2);
        }
}

TEST_CASE("cutaway kept: clip turntables, axis-aligned and oblique, read the kept cells bit for bit") {
    const Volume vol = makeSphereVolume(48);
    for (bool cap : {false, true}) {
        for (const Cutaway& base : {clip(1, 0, 0, 23.5), clip(0.6, 0.5, 0.62, 30), clip(-1, 0.3, 0, -10)}) {
            Cutaway cut = base;
            cut.cap = cap;
            checkTurntable(vol, cut, NormalSource::Central, 2);
        }
        Cutaway both = crop(5, 40, 0, 47, 8, 40);
        both.planes = {{1, 1, 0, 50}};
        both.cap = cap;
        checkTurntable(vol, both, NormalSource::Gradient, 3);
    }
}

TEST_CASE("cutaway kept: one thread and three give the kept cut images alike") {
    const Volume vol = makeSphereVolume(48);
    Cutaway cut = crop(0, 24, 0, 24, 0, 47);
    checkTurntable(vol, cut, NormalSource::Central, 1);
    checkTurntable(vol, cut, NormalSource::Central, 3);
    Renderer one(vol), three(vol);
    for (int k = 0; k < 3; ++k) {
        RenderOptions a = cutTurn(cut, k, NormalSource::Gradient, 1), b = cutTurn(cut, k, NormalSource::Gradient, 3);
        a.keep_surface_cells = b.keep_surface_cells = true;
        CHECK(sameImage(one.render(testTable(), a), three.render(testTable(), b)));
    }
}

TEST_CASE("cutaway kept: cells kept by an uncut frame serve a cut one, and back") {
    const Volume vol = makeSphereVolume(48);
    checkKeptCellsServeBoth(vol, cutTurn(crop(0, 30, 0, 47, 0, 30), 2, NormalSource::Gradient, 2),
                            cutTurn(Cutaway{}, 1, NormalSource::Gradient, 2));
}

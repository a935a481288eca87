// SPDX-License-Identifier: BSD-3-Clause
// The layered band loop (render/cpu/layered_band_loop.h) reading each layer's kept surface cells
// instead of scanning the volume: for nested translucent spheres, the views of a turntable drawn
// from the kept cells have the bits of the same views scanned afresh, with 1 and 2 threads, without
// occlusion culling, for uint8 and float samples and for isovalues whose cells straddle both
// layers (where the merge of the layers' cells by position decides the order); the kept cells
// are collected once per scene and collected again when a layer changes.
#include <catch2/catch.hpp>

#include <cstring>
#include <string>
#include <vector>

#include "formats/volume/builtin.h"
#include "formats/volume/volume.h"
#include "render/renderer.h"
#include "tests/render/same_image.h"
#include "tests/render/test_tables.h"

using namespace isoplane;

namespace {

SurfaceLayer layer(double iso, double opacity, std::array<double, 3> color) {
    SurfaceLayer l;
    l.iso = iso, l.opacity = opacity, l.color = color;
    return l;
}

// A translucent outer sphere at outer_iso over the opaque inner one, from view k of a turntable
// with elevations and axis-aligned directions among them.
RenderOptions scene(double outer_iso, int k, int threads) {
    RenderOptions o;
    o.surfaces = {layer(127.5, 1, Lighting().surface), layer(outer_iso, 0.3, {0.9, 0.3, 0.2})};
    o.threads = threads;
    const double views[][2] = {{30, 20}, {-90, 0}, {200, -35}, {115, 60}};
    if (k < 4) {
        o.view.azimuth_deg = views[k][0], o.view.elevation_deg = views[k][1];
    } else {
        o.view.use_direction = true;
        o.view.direction = k == 4 ? std::array<double, 3>{0, 0, -1} : std::array<double, 3>{0.3, -0.5, 0.8};
    }
    return o;
}

// The same volume in float samples.
struct FloatCopy {
    std::vector<float> samples;
    Volume volume;
    explicit FloatCopy(const Volume& v) : samples(v.dims[0] * v.dims[1] * v.dims[2]), volume(v) {
        const uint8_t* p = static_cast<const uint8_t*>(v.data);
        for (size_t i = 0; i < samples.size(); ++i) samples[i] = float(p[i]);
        volume.type = ScalarType::Float32;
        volume.data = samples.data();
    }
};

// Every view of the turntable drawn by one renderer keeping the layers' cells, against a renderer
// scanning the volume for each; returns the kept statistics of the views.
std::vector<std::string> checkKeptAgainstScan(const Volume& vol, double outer_iso, int threads, bool occlusion) {
    Renderer kept(vol), scanned(vol);
    std::vector<std::string> status;
    for (int k = 0; k < 6; ++k) {
        INFO("view " << k << ", threads " << threads << ", occlusion " << occlusion << ", outer " << outer_iso);
        RenderOptions o = scene(outer_iso, k, threads);
        o.occlusion = occlusion;
        RenderOptions keep = o;
        keep.keep_surface_cells = true;
        RenderStats st, scan_st;
        const Image a = kept.render(testTable(), keep, &st);
        const Image b = scanned.render(testTable(), o, &scan_st);
        CHECK(sameImage(a, b));
        CHECK(st.cells_composited > 1000);
        CHECK(st.surface_cells_bytes > 0);
        CHECK(std::string(scan_st.surface_cells_kept) == "off");
        status.push_back(st.surface_cells_kept);
    }
    return status;
}

}  // namespace

TEST_CASE("layered kept cells: every view has the bits of the volume scan", "[cpu][over][kept]") {
    const Volume vol = makeSphereVolume(64);
    // 60 lies two voxels outside 127.5; at 120 many cells straddle both isovalues.
    const double outer_iso = GENERATE(60.0, 120.0);
    for (int threads : {1, 2}) {
        const std::vector<std::string> status = checkKeptAgainstScan(vol, outer_iso, threads, true);
        CHECK(status.front() == "built");
        for (size_t k = 1; k < status.size(); ++k) CHECK(status[k] == "reused");
    }
    checkKeptAgainstScan(vol, outer_iso, 2, false);
}

TEST_CASE("layered kept cells: float samples read from the kept cells as the scan reads them", "[cpu][over][kept]") {
    const Volume u8 = makeSphereVolume(48);
    const FloatCopy copy(u8);
    checkKeptAgainstScan(copy.volume, 120.0, 2, true);
}

TEST_CASE("layered kept cells: a changed layer collects again, back-facing blocks are skipped", "[cpu][over][kept]") {
    const Volume vol = makeSphereVolume(64);
    Renderer r(vol);
    RenderOptions o = scene(60, 0, 2);
    o.keep_surface_cells = true;
    RenderStats first, again, changed;
    r.render(testTable(), o, &first);
    r.render(testTable(), o, &again);
    CHECK(std::string(first.surface_cells_kept) == "built");
    CHECK(std::string(again.surface_cells_kept) == "reused");
    CHECK(again.blocks_backfacing > 0);  // the far halves of both spheres
    CHECK(first.surface_cells_bytes == again.surface_cells_bytes);
    o.surfaces[1].iso = 90;
    const Image moved = r.render(testTable(), o, &changed);
    CHECK(std::string(changed.surface_cells_kept) == "built");
    RenderOptions scan = o;
    scan.keep_surface_cells = false;
    CHECK(sameImage(moved, Renderer(vol).render(testTable(), scan)));
}

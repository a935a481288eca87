// SPDX-License-Identifier: BSD-3-Clause
// The 'over' composite step (render/cpu/composite_over.h) through the renderer: translucent
// layers of the built-in sphere (nested spheres, the outer one translucent over the inner), each
// pixel against the two opaque surfaces drawn alone, occlusion culling and thread counts that leave
// the image unchanged, one opaque layer equal to --iso bit for bit, and the refusals.
#include <catch2/catch.hpp>

#include <cmath>
#include <cstring>
#include <vector>

#include "formats/volume/builtin.h"
#include "formats/volume/volume.h"
#include "render/mask_kernel.h"
#include "render/ops/operator.h"
#include "render/renderer.h"
#include "tests/render/same_image.h"
#include "tests/render/test_tables.h"
#include "tests/skip.h"

using namespace isoplane;

namespace {

constexpr double kOuterIso = 60, kInnerIso = 127.5;

SurfaceLayer layer(double iso, double opacity, std::array<double, 3> color) {
    SurfaceLayer l;
    l.iso = iso, l.opacity = opacity, l.color = color;
    return l;
}

RenderOptions view(int threads) {
    RenderOptions o;
    o.view.azimuth_deg = 30, o.view.elevation_deg = 20;
    o.threads = threads;
    return o;
}

// The outer sphere at opacity a (reddish) over the inner one (opaque, the default colour).
RenderOptions nested(double a, int threads) {
    RenderOptions o = view(threads);
    o.surfaces = {layer(kInnerIso, 1, Lighting().surface), layer(kOuterIso, a, {0.9, 0.3, 0.2})};
    return o;
}

// One opaque surface through the 'over' operator (no crack-closing resolve), in colour.
Image single(Renderer& r, double iso, std::array<double, 3> color) {
    RenderOptions o = view(2);
    o.iso = iso;
    o.composite = CompositeMode::Over;
    o.lighting.surface = color;
    return r.render(testTable(), o);
}

}  // namespace

TEST_CASE("nested spheres: the translucent outer layer is 'over' the inner one, pixel by pixel", "[cpu][over]") {
    const Volume vol = makeSphereVolume(64);
    Renderer r(vol);
    const double a = 0.5;
    // 60 lies two voxels outside 127.5; 120 a quarter voxel, so that many cells straddle both
    // isovalues and must draw the outer layer first.
    const double outer_iso = GENERATE(kOuterIso, 120.0);
    INFO("outer isovalue " << outer_iso);
    RenderOptions layered = nested(a, 2);
    layered.surfaces[1].iso = outer_iso;
    const Image both = r.render(testTable(), layered);
    const Image outer = single(r, outer_iso, {0.9, 0.3, 0.2});
    const Image inner = single(r, kInnerIso, Lighting().surface);
    REQUIRE(both.rgba.size() == outer.rgba.size());
    REQUIRE(both.rgba.size() == inner.rgba.size());
    // Where both surfaces cover a pixel wholly, each sub-sample sees a of the outer layer's colour
    // and (1 - a) of the inner's: the pixel is a C_outer + (1 - a) C_inner, and opaque.
    size_t checked = 0, outer_only = 0;
    double worst = 0;
    for (size_t p = 0; p < both.rgba.size(); p += 4) {
        if (outer.rgba[p + 3] == 1.0f && inner.rgba[p + 3] == 1.0f) {
            ++checked;
            CHECK(both.rgba[p + 3] == 1.0f);
            for (int c = 0; c < 3; ++c)
                worst = std::max(worst, std::fabs(double(both.rgba[p + c]) -
                                                  (a * outer.rgba[p + c] + (1 - a) * inner.rgba[p + c])));
        } else if (outer.rgba[p + 3] == 1.0f && inner.rgba[p + 3] == 0.0f) {
            // The rim of the outer sphere alone: translucent, alpha a.
            ++outer_only;
            CHECK(std::fabs(both.rgba[p + 3] - a) < 1e-6);
            for (int c = 0; c < 3; ++c) CHECK(std::fabs(both.rgba[p + c] - a * outer.rgba[p + c]) < 1e-6);
        }
    }
    INFO("pixels covered by both: " << checked << ", by the outer only: " << outer_only);
    CHECK(checked > 1000);
    CHECK(outer_only > 50);
    CHECK(worst < 1e-5);
}

TEST_CASE("layers: occlusion culling and thread counts leave the image unchanged", "[cpu][over]") {
    const Volume vol = makeSphereVolume(64);
    Renderer r(vol);
    RenderStats culled_stats, plain_stats;
    const Image culled = r.render(testTable(), nested(0.3, 1), &culled_stats);
    RenderOptions plain = nested(0.3, 1);
    plain.occlusion = false;
    CHECK(sameImage(culled, r.render(testTable(), plain, &plain_stats)));
    // The inner sphere is opaque: culling skips what lies behind it, and only that.
    CHECK(culled_stats.cells_occluded + culled_stats.blocks_occluded > 0);
    CHECK(plain_stats.cells_occluded + plain_stats.blocks_occluded == 0);
    RenderOptions no_skip = nested(0.3, 1);
    no_skip.skip = false;
    CHECK(sameImage(culled, r.render(testTable(), no_skip)));
    for (int threads : {2, 3, 7}) {
        INFO("threads " << threads);
        CHECK(sameImage(culled, r.render(testTable(), nested(0.3, threads))));
    }
}

TEST_CASE("layers: translucent layers only never finish a pixel, so nothing is culled", "[cpu][over]") {
    const Volume vol = makeSphereVolume(48);
    Renderer r(vol);
    RenderOptions o = view(2);
    o.surfaces = {layer(kOuterIso, 0.4, {0.2, 0.8, 0.3}), layer(kInnerIso, 0.6, {0.8, 0.8, 0.8})};
    RenderStats st;
    const Image im = r.render(testTable(), o, &st);
    CHECK(st.cells_occluded + st.blocks_occluded == 0);
    float most = 0;
    for (size_t p = 3; p < im.rgba.size(); p += 4) most = std::max(most, im.rgba[p]);
    // Two front-facing layers over a sub-sample: 1 - 0.6 * 0.4 at most.
    CHECK(most > 0.7f);
    CHECK(most <= 0.76f + 1e-6f);
    // The layers' order in the list does not matter: they are drawn by ascending isovalue.
    std::swap(o.surfaces[0], o.surfaces[1]);
    CHECK(sameImage(im, r.render(testTable(), o)));
}

TEST_CASE("one opaque layer in the default colour is --iso bit for bit", "[cpu][over]") {
    const Volume vol = makeSphereVolume(48);
    Renderer r(vol);
    for (CompositeMode mode : {CompositeMode::Coverage, CompositeMode::Add}) {
        RenderOptions iso = view(2), one = view(2);
        iso.composite = one.composite = mode;
        iso.iso = kInnerIso;
        one.surfaces = {layer(kInnerIso, 1, Lighting().surface)};
        CHECK(sameImage(r.render(testTable(), iso), r.render(testTable(), one)));
    }
}

TEST_CASE("layers: bad scenes are refused with a message", "[cpu][over]") {
    const Volume vol = makeSphereVolume(32);
    Renderer r(vol);
    RenderOptions both = nested(0.5, 1);
    both.iso = kInnerIso;
    CHECK_THROWS_WITH(r.render(testTable(), both), Catch::Contains("--iso and --surface"));
    RenderOptions bad = nested(1.5, 1);
    CHECK_THROWS_WITH(r.render(testTable(), bad), Catch::Contains("opacity"));
    RenderOptions zero = nested(0, 1);
    CHECK_THROWS_WITH(r.render(testTable(), zero), Catch::Contains("opacity"));
    RenderOptions add = nested(0.5, 1);
    add.composite = CompositeMode::Add;
    CHECK_THROWS_WITH(r.render(testTable(), add), Catch::Contains("--composite coverage or over"));
    RenderOptions many = view(1);
    for (int k = 0; k < 17; ++k) many.surfaces.push_back(layer(50 + k, 0.5, {1, 1, 1}));
    CHECK_THROWS_WITH(r.render(testTable(), many), Catch::Contains("at most 16"));
}

TEST_CASE("layers: the recorded changes replay into the same image", "[cpu][over]") {
    const Volume vol = makeSphereVolume(48);
    Renderer r(vol);
    Image image;
    std::vector<std::vector<PixelEvent>> events;
    r.render(testTable(), nested(0.5, 2), image, nullptr, &events);
    std::vector<float> replayed(image.rgba.size(), 0.0f);
    size_t count = 0;
    for (const std::vector<PixelEvent>& band : events) {
        replayEvents(CompositeMode::Over, band.data(), band.size(), 0, replayed.size() / 4, replayed.data(), nullptr);
        count += band.size();
    }
    CHECK(count > 1000);
    CHECK(std::memcmp(replayed.data(), image.rgba.data(), replayed.size() * sizeof(float)) == 0);
}

TEST_CASE("layers: two isovalues crossed within one cell are drawn front one first", "[cpu][over]") {
    // A ramp rising along z (40 per sample) seen along +z: the rays enter 50 and then 70 inside
    // the cells between z = 1 and z = 2, so each of those cells holds both fragments, and only
    // the order within the cell puts the translucent 50 over the opaque 70.
    const std::array<size_t, 3> dims{10, 10, 4};
    std::vector<uint8_t> samples(dims[0] * dims[1] * dims[2]);
    for (size_t i = 0; i < samples.size(); ++i) samples[i] = uint8_t(40 * (i / (dims[0] * dims[1])));
    Volume vol;
    vol.dims = dims, vol.spacing = {1, 1, 1}, vol.type = ScalarType::UInt8, vol.data = samples.data();
    vol.source = "ramp";
    Renderer r(vol);
    RenderOptions o;
    o.view.use_direction = true, o.view.direction = {0.05, 0.03, 1};
    o.view.scale = 4;
    o.threads = 1;
    const double a = 0.4;
    RenderOptions layered = o, front = o, back = o;
    layered.surfaces = {layer(70, 1, Lighting().surface), layer(50, a, {0.2, 0.4, 0.9})};
    front.composite = back.composite = CompositeMode::Over;
    front.iso = 50, front.lighting.surface = {0.2, 0.4, 0.9};
    back.iso = 70;
    const Image both = r.render(testTable(), layered), f = r.render(testTable(), front), b = r.render(testTable(), back);
    REQUIRE(both.rgba.size() == f.rgba.size());
    size_t checked = 0;
    double worst = 0;
    for (size_t p = 0; p < both.rgba.size(); p += 4) {
        if (f.rgba[p + 3] != 1.0f || b.rgba[p + 3] != 1.0f) continue;
        ++checked;
        for (int c = 0; c < 3; ++c)
            worst = std::max(worst, std::fabs(double(both.rgba[p + c]) - (a * f.rgba[p + c] + (1 - a) * b.rgba[p + c])));
    }
    INFO("pixels covered by both: " << checked);
    CHECK(checked > 400);
    CHECK(worst < 1e-5);
}

namespace {

// A translucent layer (alpha a) over sheets of one material stacked along z (the z layers where
// in_sheet holds), seen nearly along +z at scale 4 on `threads` threads: where a ray enters both
// sheets, the pixel's alpha is 1 - (1 - a)^2, not a; and the image does not depend on the bands
// or on culling (other_threads, no occlusion).
void checkBothSheetsCount(const std::array<size_t, 3>& dims, bool (*in_sheet)(size_t z), const char* source,
                          int threads, int other_threads) {
    std::vector<uint8_t> samples(dims[0] * dims[1] * dims[2], 0);
    for (size_t i = 0; i < samples.size(); ++i)
        if (in_sheet(i / (dims[0] * dims[1]))) samples[i] = 200;
    Volume vol;
    vol.dims = dims, vol.spacing = {1, 1, 1}, vol.type = ScalarType::UInt8, vol.data = samples.data();
    vol.source = source;
    Renderer r(vol);
    RenderOptions o;
    o.view.use_direction = true, o.view.direction = {0.05, 0.03, 1};
    o.view.scale = 4;
    o.threads = threads;
    const double a = 0.4;
    o.surfaces = {layer(100, a, {0.2, 0.4, 0.9})};
    const Image im = r.render(testTable(), o);
    size_t both = 0, once = 0;
    for (size_t p = 3; p < im.rgba.size(); p += 4) {
        both += std::fabs(im.rgba[p] - (1 - (1 - a) * (1 - a))) < 1e-5;
        once += std::fabs(im.rgba[p] - a) < 1e-5;
    }
    INFO("pixels at alpha 1 - (1 - a)^2: " << both << ", at a: " << once);
    CHECK(both > 500);
    CHECK(both > 4 * once);
    RenderOptions other = o;
    other.threads = other_threads, other.occlusion = false;
    CHECK(sameImage(im, r.render(testTable(), other)));
}

}  // namespace

TEST_CASE("layers: a ray entering a translucent layer twice composites both sheets", "[cpu][over]") {
    // Two slabs of the same material along z, seen along +z: each ray enters the isosurface at
    // z = 2.5 and again at z = 7.5 (the exits face away and are not drawn). Both crossings count:
    // alpha 1 - (1 - a)^2 where both slabs cover the pixel, not a.
    checkBothSheetsCount({12, 12, 12}, [](size_t z) { return (z >= 3 && z <= 4) || (z >= 8 && z <= 9); },
                         "two slabs", 1, 3);
}

TEST_CASE("layers: a second sheet close behind the first counts, its rays tested", "[cpu][over]") {
    // Two sheets one sample thick, one empty sample apart along z: each ray enters the layer at
    // z = 2.5, leaves it at 3.5 and enters again at 4.5, two cells behind the first entry: closer
    // than two cells' depth plus a grazing slack, and counted because the rays through the
    // second cells' sub-samples rise through the isovalue inside them.
    checkBothSheetsCount({12, 12, 10}, [](size_t z) { return z == 3 || z == 5; }, "two thin sheets", 2, 1);
}

TEST_CASE("layers: the same bits with either mask kernel", "[cpu][over]") {
    const MaskKernel saved = maskKernel();
    if (!maskKernelRuns(MaskKernel::Avx2)) {
        ++isoplane_test::skippedFiles();
        WARN("skipped: this build or CPU does not run the AVX2 mask kernel");
        return;
    }
    const Volume sphere = makeSphereVolume(48);
    // Two thin sheets of one translucent layer, one behind the other: second sheets, rays tested.
    const std::array<size_t, 3> dims{12, 12, 10};
    std::vector<uint8_t> sheets(dims[0] * dims[1] * dims[2], 0);
    for (size_t i = 0; i < sheets.size(); ++i) {
        const size_t z = i / (dims[0] * dims[1]);
        if (z == 3 || z == 6) sheets[i] = 200;
    }
    Volume two_sheets;
    two_sheets.dims = dims, two_sheets.spacing = {1, 1, 1}, two_sheets.type = ScalarType::UInt8;
    two_sheets.data = sheets.data(), two_sheets.source = "two sheets";
    struct Scene {
        const char* what;
        const Volume* vol;
        RenderOptions opt;
        bool keep;  // drawn from the cells a view 20 degrees before kept
    };
    RenderOptions magnified = nested(0.3, 2);
    magnified.view.scale = 4, magnified.view.azimuth_deg = -50;
    RenderOptions band_clipped = nested(0.5, 3);
    band_clipped.view.scale = 1.7;
    RenderOptions kept = nested(0.3, 2);
    kept.keep_surface_cells = true;
    RenderOptions sheet;
    sheet.view.use_direction = true, sheet.view.direction = {0.05, 0.03, 1};
    sheet.view.scale = 4, sheet.threads = 2;
    sheet.surfaces = {layer(100, 0.4, {0.2, 0.4, 0.9})};
    const Scene scenes[] = {{"nested spheres, 1 thread", &sphere, nested(0.3, 1), false},
                            {"magnified, 2 threads", &sphere, magnified, false},
                            {"clipped by 3 bands", &sphere, band_clipped, false},
                            {"kept cells, a second view", &sphere, kept, true},
                            {"second sheets", &two_sheets, sheet, false}};
    for (const Scene& sc : scenes) {
        INFO(sc.what);
        Image images[2];
        for (int k = 0; k < 2; ++k) {
            setMaskKernel(k == 0 ? MaskKernel::Baseline : MaskKernel::Avx2);
            Renderer r(*sc.vol);
            if (sc.keep) {
                RenderOptions first = sc.opt;
                first.view.azimuth_deg -= 20;
                r.render(testTable(), first);
            }
            images[k] = r.render(testTable(), sc.opt);
        }
        double alpha = 0;
        for (size_t p = 3; p < images[0].rgba.size(); p += 4) alpha += images[0].rgba[p];
        CHECK(alpha > 100);
        CHECK(sameImage(images[0], images[1]));
    }
    setMaskKernel(saved);
}

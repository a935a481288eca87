// SPDX-License-Identifier: BSD-3-Clause
// Whole-scene checks of the renderer (render/renderer.h) on built-in and shared volumes.
#include <catch2/catch.hpp>

#include <cmath>
#include <cstdio>
#include <atomic>
#include <memory>
#include <thread>
#include <vector>

#include "formats/volume/builtin.h"
#include "formats/volume/volume.h"
#include "render/renderer.h"
#include "tests/render/test_tables.h"
#include "tests/skip.h"
#include "tests/test_util.h"

using namespace isoplane;

namespace {

constexpr double kPi = 3.14159265358979323846;


// Alpha-weighted mean of the straight colour: sum(C) / sum(alpha), per channel averaged.
double meanColour(const Image& im) {
    double c = 0, a = 0;
    for (size_t i = 0; i < im.rgba.size(); i += 4) {
        c += (im.rgba[i] + im.rgba[i + 1] + im.rgba[i + 2]) / 3.0;
        a += im.rgba[i + 3];
    }
    return c / a;
}

// The built-in sphere's field sampled at world points (x Sx, y Sy, z Sz), centre (n-1)/2 in world
// units, rounded to uint8 like makeSphereVolume.
struct OwnedVolume {
    std::vector<uint8_t> samples;
    Volume volume;
};
std::unique_ptr<OwnedVolume> sphereSampled(size_t n, const std::array<size_t, 3>& dims,
                                           const std::array<double, 3>& spacing) {
    auto out = std::make_unique<OwnedVolume>();
    out->samples.resize(dims[0] * dims[1] * dims[2]);
    for (size_t z = 0; z < dims[2]; ++z)
        for (size_t y = 0; y < dims[1]; ++y)
            for (size_t x = 0; x < dims[0]; ++x) {
                const double f = sphereField({x * spacing[0], y * spacing[1], z * spacing[2]}, n);
                out->samples[x + dims[0] * (y + dims[1] * z)] = uint8_t(std::clamp(std::round(f), 0.0, 255.0));
            }
    out->volume.dims = dims;
    out->volume.spacing = spacing;
    out->volume.type = ScalarType::UInt8;
    out->volume.data = out->samples.data();
    out->volume.source = "test sphere";
    return out;
}

RenderOptions options(double az, double el) {
    RenderOptions o;
    o.iso = kSphereLevel;
    o.view.azimuth_deg = az;
    o.view.elevation_deg = el;
    o.threads = 1;
    return o;
}

// The renderer's two pipelines: the default (coverage masks, gradient normals) and the paper's.
struct Pipeline {
    CompositeMode composite;
    NormalSource normals;
};
constexpr Pipeline kPipelines[] = {{CompositeMode::Coverage, NormalSource::Central},
                                   {CompositeMode::Add, NormalSource::Table}};
RenderOptions options(double az, double el, const Pipeline& p) {
    RenderOptions o = options(az, el);
    o.composite = p.composite;
    o.normals = p.normals;
    return o;
}

// FNV-1a 64 of the image's float bytes.
uint64_t imageHash(const Image& im) {
    uint64_t h = 0xcbf29ce484222325ull;
    const auto* bytes = reinterpret_cast<const unsigned char*>(im.rgba.data());
    for (size_t i = 0; i < im.rgba.size() * sizeof(float); ++i) h = (h ^ bytes[i]) * 0x100000001b3ull;
    return h;
}

}  // namespace

TEST_CASE("the sphere's total coverage matches the area of its disc") {
    const size_t n = 128;
    const Volume vol = makeSphereVolume(n);
    Renderer renderer(vol);
    const double disc = kPi * sphereRadius(n) * sphereRadius(n);  // pixel_size = 1
    for (QuantMode q : {QuantMode::Cell, QuantMode::Clamp, QuantMode::Scale})
        for (auto view : {std::array<double, 2>{30, 20}, {0, 0}, {45, 35.26}, {-110, -60}}) {
            RenderOptions o = options(view[0], view[1], kPipelines[1]);
            o.quant = q;
            RenderStats st;
            const Image im = renderer.render(testTable(), o, &st);
            const double rel = alphaSum(im) / disc - 1, geometric = st.projected_area / disc - 1;
            INFO("quant " << quantModeName(q) << " view " << view[0] << "," << view[1] << ": coverage error " << rel
                          << ", projected-area error " << geometric);
            std::printf("coverage %s %g,%g: %+.5f (fragments %+.5f)\n", quantModeName(q), view[0], view[1], rel,
                        geometric);
            // docs/design/renderer.md, "Coverage of the test sphere", derives these bounds: the fragments'
            // projected areas exceed the disc (quantized planes are rougher than the sphere), and
            // 'add' can only discard the excess of a pixel, never create coverage, so the image
            // lies between the disc minus the unfilled share and the fragment total.
            CHECK(geometric > -0.01);
            CHECK(geometric < 0.10);
            CHECK(rel > -0.035);
            CHECK(rel < 0.01);
            CHECK(alphaSum(im) <= st.projected_area * 1.0005);
        }
}

TEST_CASE("coverage compositing closes the sphere: opaque interior, total coverage of its disc") {
    // Interior: pixels whose centre lies more than 2 pixels inside the disc's outline (all their
    // sub-samples see the sphere). The paper's 'add' leaves 43 % of them below 1 on sphere 256
    // (docs/results/2026-12-12-speed-vs-error.md); the masks must leave at most 1 %, and the total within 0.5 % of the disc,
    // in cell mode (measured: none open, -0.35 % .. -0.08 %).
    const size_t n = 128;
    const Volume vol = makeSphereVolume(n);
    Renderer renderer(vol);
    const double R = sphereRadius(n), disc = kPi * R * R;
    for (QuantMode q : {QuantMode::Cell, QuantMode::Clamp, QuantMode::Scale})
        for (auto view : {std::array<double, 2>{30, 20}, {0, 0}, {45, 35.26}, {-110, -60}}) {
            RenderOptions o = options(view[0], view[1], kPipelines[0]);
            o.quant = q;
            RenderStats st;
            const Image im = renderer.render(testTable(), o, &st);
            const Camera cam = makeCamera(o.view, vol.dims, vol.spacing);
            const double c = (double(n) - 1) / 2;
            const double cu = cam.px({c, c, c}), cv = cam.py({c, c, c});
            size_t interior = 0, open = 0;
            for (int y = 0; y < im.height; ++y)
                for (int x = 0; x < im.width; ++x) {
                    if (std::hypot(x + 0.5 - cu, y + 0.5 - cv) > R - 2) continue;
                    ++interior;
                    open += im.pixel(x, y)[3] < 0.999f;
                }
            const double rel = alphaSum(im) / disc - 1;
            INFO("quant " << quantModeName(q) << " view " << view[0] << "," << view[1] << ": " << open << " of "
                          << interior << " interior pixels open, coverage error " << rel);
            std::printf("coverage masks %s %g,%g: %zu of %zu interior open, %+.5f, %llu closed\n", quantModeName(q),
                        view[0], view[1], open, interior, rel, (unsigned long long)st.pixels_closed);
            CHECK(interior > 10000);
            if (q == QuantMode::Cell) {
                CHECK(double(open) <= 0.01 * double(interior));
                CHECK(std::fabs(rel) < 0.005);
                // Cracks closed by the resolve: 2.1 % .. 5.3 % of the interior (most along an axis).
                CHECK(double(st.pixels_closed) < 0.08 * double(interior));
            } else {
                // Clamp and scale keep about one bit per voxel of this ramp (paper section 5.1):
                // rougher planes, so more cracks to close.
                CHECK(double(open) <= 0.03 * double(interior));
                CHECK(std::fabs(rel) < 0.03);
            }
        }
}

TEST_CASE("infinite samples render as far-off values in both pipelines") {
    // A float sphere with +inf inside and -inf outside near the surface: cell mode's range becomes
    // infinite (scale 0), plane offsets and gradients non-finite; none may reach an integer
    // conversion or a pixel.
    const isoplane_test::InvalidOperationsAllowed nans_from_infinities;
    const size_t n = 24;
    std::vector<float> samples(n * n * n);
    for (size_t z = 0; z < n; ++z)
        for (size_t y = 0; y < n; ++y)
            for (size_t x = 0; x < n; ++x)
                samples[x + n * (y + n * z)] = float(sphereField({double(x), double(y), double(z)}, n));
    samples[12 + n * (12 + n * 2)] = -INFINITY;
    samples[12 + n * (12 + n * 3)] = INFINITY;
    samples[2 + n * (12 + n * 12)] = INFINITY;
    Volume vol;
    vol.dims = {n, n, n};
    vol.type = ScalarType::Float32;
    vol.data = samples.data();
    Renderer renderer(vol);
    for (const Pipeline& pipeline : kPipelines)
        for (QuantMode q : {QuantMode::Cell, QuantMode::Clamp}) {
            RenderOptions o = options(30, 20, pipeline);
            o.quant = q;
            const Image im = renderer.render(testTable(), o);
            INFO("composite " << compositeModeName(pipeline.composite) << " quant " << quantModeName(q));
            bool finite = true;
            for (float v : im.rgba) finite = finite && std::isfinite(v) && v >= 0 && v <= 1.0001f;
            CHECK(finite);
            CHECK(alphaSum(im) > 100);
        }
}

TEST_CASE("the paper's pipeline reproduces the 1994 renderer's image bit for bit") {
    // The hash of the image isorender wrote for builtin:sphere:256 (r 8, edge-crossings, cell
    // mode, view 30,20) before the coverage pipeline existed.
    const Volume vol = makeSphereVolume(256);
    Renderer renderer(vol);
    RenderOptions o = options(30, 20, kPipelines[1]);
    o.threads = 2;
    const Image im = renderer.render(testTable(), o);
    CHECK(im.width == 349);
    CHECK(im.height == 359);
    CHECK(imageHash(im) == 0x5896529abab51f34ull);
}

TEST_CASE("images are identical with and without skipping, and for 1 and 2 threads") {
    const Volume vol = makeSphereVolume(96);
    Renderer renderer(vol);
    for (const Pipeline& pipeline : kPipelines)
    for (auto view : {std::array<double, 2>{30, 20}, {200, -45}}) {
        RenderOptions o = options(view[0], view[1], pipeline);
        RenderStats on, off, two;
        const Image a = renderer.render(testTable(), o, &on);
        o.skip = false;
        const Image b = renderer.render(testTable(), o, &off);
        o.skip = true;
        o.threads = 2;
        const Image c = renderer.render(testTable(), o, &two);
        CHECK(a.rgba == b.rgba);
        CHECK(a.rgba == c.rgba);
        CHECK(off.cells_visited == off.cells_total);
        CHECK(on.cells_visited < off.cells_visited / 2);
        CHECK(on.blocks_empty > 0);
        CHECK(on.surface_cells <= off.surface_cells);
        CHECK(two.bands > 1);
    }
}

TEST_CASE("occlusion culls cells and blocks without changing a pixel, for every footprint size") {
    // 3 x 3 footprints (unit spacing), 4 x 4 (1 x 1 x 2 seen nearly side-on: the map's four-byte
    // row test) and 5 x 5 (scale 2: the general path), with 1 and 2 threads (band edges).
    auto uniform = sphereSampled(97, {97, 97, 97}, {1, 1, 1});
    auto coarse = sphereSampled(97, {97, 97, 49}, {1, 1, 2});
    struct Case {
        const Volume* volume;
        double az, el, scale;
    };
    for (const Case& c : {Case{&uniform->volume, 30, 20, 1}, Case{&coarse->volume, 10, -5, 1},
                          Case{&uniform->volume, 200, -45, 2}}) {
        Renderer renderer(*c.volume);
        for (const Pipeline& pipeline : kPipelines)
        for (int threads : {1, 2}) {
            RenderOptions o = options(c.az, c.el, pipeline);
            o.view.scale = c.scale;
            o.threads = threads;
            RenderStats on, off;
            const Image a = renderer.render(testTable(), o, &on);
            o.skip = false;
            const Image b = renderer.render(testTable(), o, &off);
            INFO("view " << c.az << "," << c.el << " scale " << c.scale << " threads " << threads << " footprint "
                         << on.footprint << " composite " << compositeModeName(pipeline.composite));
            CHECK(a.rgba == b.rgba);
            CHECK(on.cells_occluded > 0);
            CHECK(on.cells_occluded + on.backfacing_cells < off.backfacing_cells + off.surface_cells);
            CHECK(off.cells_occluded == 0);
            CHECK(on.cells_changing == -1);
            // Skipping without occlusion draws every surface cell, in the same order.
            o.skip = true;
            o.occlusion = false;
            RenderStats no_occ;
            CHECK(renderer.render(testTable(), o, &no_occ).rgba == a.rgba);
            CHECK(no_occ.surface_cells == off.surface_cells);
            CHECK(no_occ.cells_composited == off.cells_composited);
            CHECK(no_occ.cells_occluded == 0);
            // Exactness in numbers: the cells that change a pixel are the same set with and
            // without culling.
            o.occlusion = true;
            o.audit_occlusion = true;
            RenderStats audit_on, audit_off;
            CHECK(renderer.render(testTable(), o, &audit_on).rgba == a.rgba);
            o.skip = false;
            CHECK(renderer.render(testTable(), o, &audit_off).rgba == a.rgba);
            CHECK(audit_on.threads == 1);
            CHECK(audit_on.cells_changing > 0);
            CHECK(audit_on.cells_changing == audit_off.cells_changing);
            CHECK(audit_on.cells_changing <= int64_t(audit_on.cells_composited));
            CHECK(audit_on.cells_composited <= audit_off.cells_composited);  // equal on one convex surface
        }
    }
}

TEST_CASE("an image buffer reused across views gives the fresh render's image") {
    const Volume vol = makeSphereVolume(96);
    Renderer renderer(vol);
    Image reused;
    for (int threads : {1, 2})
        for (auto view : {std::array<double, 2>{30, 20}, {37, 20}, {200, -45}, {0, 90}}) {
            RenderOptions o = options(view[0], view[1]);
            o.threads = threads;
            renderer.render(testTable(), o, reused);
            const Image fresh = renderer.render(testTable(), o);
            CHECK(reused.width == fresh.width);
            CHECK(reused.height == fresh.height);
            CHECK(reused.rgba == fresh.rgba);
        }
}

TEST_CASE("float volumes: identical images for threads and skipping, same surface cells in every mode") {
    const Volume vol = makeMarschnerLobbVolume(48);
    Renderer renderer(vol);
    uint64_t surface = 0;
    for (QuantMode q : {QuantMode::Cell, QuantMode::Scale, QuantMode::Clamp}) {
        RenderOptions o = options(30, 20);
        o.iso = kMarschnerLobbLevel;
        o.quant = q;
        o.clamp_step = 0.05;
        RenderStats st;
        o.skip = false;
        const Image a = renderer.render(testTable(), o, &st);
        if (surface == 0) surface = st.surface_cells;
        CHECK(st.surface_cells == surface);  // quantization keeps inside and outside
        CHECK(st.surface_cells > 1000);
        o.skip = true;
        o.threads = 2;
        const Image b = renderer.render(testTable(), o, nullptr);
        CHECK(a.rgba == b.rgba);
        CHECK(alphaSum(a) > 100);
    }
}

TEST_CASE("a volume mirrored in x, seen along the mirrored direction, gives the mirrored image") {
    const size_t n = 96;
    // An off-centre sphere so that the mirror is not a symmetry of the volume.
    auto a = std::make_unique<OwnedVolume>();
    const size_t X = n + 17;
    a->samples.resize(X * n * n);
    for (size_t z = 0; z < n; ++z)
        for (size_t y = 0; y < n; ++y)
            for (size_t x = 0; x < X; ++x)
                a->samples[x + X * (y + n * z)] =
                    uint8_t(std::clamp(std::round(sphereField({double(x) - 17 * (x > 60), double(y), double(z)}, n)), 0.0, 255.0));
    a->volume.dims = {X, n, n};
    a->volume.type = ScalarType::UInt8;
    a->volume.data = a->samples.data();
    std::vector<uint8_t> mirrored(a->samples.size());
    for (size_t z = 0; z < n; ++z)
        for (size_t y = 0; y < n; ++y)
            for (size_t x = 0; x < X; ++x) mirrored[(X - 1 - x) + X * (y + n * z)] = a->samples[x + X * (y + n * z)];
    Volume b = a->volume;
    b.data = mirrored.data();
    Renderer ra(a->volume), rb(b);
    for (const Pipeline& pipeline : kPipelines) {
    RenderOptions o = options(0, 0, pipeline);
    o.view.use_direction = true;
    o.view.direction = {0.45, -0.7, -0.3};
    const Image ia = ra.render(testTable(), o, nullptr);
    o.view.direction = {-0.45, -0.7, -0.3};
    const Image ib = rb.render(testTable(), o, nullptr);
    REQUIRE(ia.width == ib.width);
    REQUIRE(ia.height == ib.height);
    double max_diff = 0, sum_diff = 0;
    for (int y = 0; y < ia.height; ++y)
        for (int x = 0; x < ia.width; ++x)
            for (int c = 0; c < 4; ++c) {
                const double d = std::fabs(ia.pixel(x, y)[c] - ib.pixel(ia.width - 1 - x, y)[c]);
                max_diff = std::max(max_diff, d);
                sum_diff += d;
            }
    const double mean_diff = sum_diff / (4.0 * ia.width * ia.height);
    std::printf("mirror: max %.5f mean %.6f coverage %.6f vs %.6f\n", max_diff, mean_diff, alphaSum(ia), alphaSum(ib));
    // Not bit-identical: a mirrored marker has a different sub-pixel fraction, so its footprint
    // comes from another of the 20 x 20 sampled positions (up to 1/20 pixel apart); with coverage
    // masks a sub-sample on a polygon's edge may fall to either side of it in fixed point, and
    // the resolve may then close one image's pixel and not the other's.
    INFO("composite " << compositeModeName(pipeline.composite));
    CHECK(mean_diff < 5e-3);
    CHECK(max_diff < (pipeline.composite == CompositeMode::Add ? 0.1 : 0.5));
    CHECK(alphaSum(ib) == Approx(alphaSum(ia)).epsilon(2e-3));
    }
}

TEST_CASE("a 1x1x2 volume renders like the same sphere sampled at uniform spacing") {
    const size_t n = 129;  // 2 * (65 - 1) = 128 = n - 1: both volumes span the same box
    auto uniform = sphereSampled(n, {n, n, n}, {1, 1, 1});
    auto coarse = sphereSampled(n, {n, n, 65}, {1, 1, 2});
    Renderer ru(uniform->volume), rc(coarse->volume);
    for (auto view : {std::array<double, 2>{30, 20}, {90, 60}, {10, -5}}) {
        RenderOptions o = options(view[0], view[1]);
        RenderStats su, sc;
        const Image iu = ru.render(testTable(), o, &su);
        const Image ic = rc.render(testTable(), o, &sc);
        REQUIRE(iu.width == ic.width);
        REQUIRE(iu.height == ic.height);
        CHECK(sc.footprint >= su.footprint);
        if (view[1] == -5) CHECK(sc.footprint == 4);  // the 2-unit z edge seen nearly side-on
        const double cov = alphaSum(ic) / alphaSum(iu) - 1, col = meanColour(ic) - meanColour(iu);
        std::printf("non-uniform %g,%g: coverage %+.5f mean colour %+.5f\n", view[0], view[1], cov, col);
        // Both images lose 1.5-3 % of the disc to unfilled pixels (see the coverage test); the
        // coarser sampling changes that loss, not the geometry: 3 % on coverage, 1 % on colour.
        CHECK(std::fabs(cov) < 0.03);
        CHECK(std::fabs(col) < 0.01);
    }
}

TEST_CASE("shared datasets: surface cells match the data README's active-cell counts") {
    // The README counts a corner inside when value >= iso, i.e. value > iso - 0.5 for the integer
    // samples of these volumes; the renderer's count must agree exactly (uint8 and int16 paths).
    struct Case {
        const char* file;
        double iso;
        uint64_t active;
    };
    const Case cases[] = {{"engine/engine.nhdr", 80, 293070},   {"engine/engine.nhdr", 190, 67153},
                          {"bonsai/bonsai.nhdr", 40, 432535},   {"bonsai/bonsai.nhdr", 100, 224066},
                          {"bonsai/bonsai.nhdr", 190, 122626},  {"heptane/heptane.nhdr", 30, 535006},
                          {"heptane/heptane.nhdr", 100, 269200}, {"stent/stent.nhdr", 250, 201319},
                          {"stent/stent.nhdr", 800, 33688},     {"headsq/headsq.nhdr", 500, 28612},
                          {"headsq/headsq.nhdr", 1150, 38432}};
    std::string loaded;
    Volume vol;
    std::unique_ptr<Renderer> renderer;
    for (const Case& c : cases) {
        const std::string path = std::string(ISOPLANE_SHARED_DATA) + "/" + c.file;
        if (path != loaded) {
            // Only an absent file is a skip: one that exists must load.
            if (!isoplane_test::skipUnlessPresent(path)) continue;
            vol = loadVolume(path);
            loaded = path;
            renderer = std::make_unique<Renderer>(vol);
        }
        RenderOptions o = options(30, 20);
        o.skip = false;
        o.threads = 2;
        o.iso = c.iso - 0.5;
        RenderStats st;
        renderer->render(testTable(), o, &st);
        INFO(c.file << " at " << c.iso);
        CHECK(st.surface_cells == c.active);
        CHECK(st.cells_visited == st.cells_total);
    }
}

TEST_CASE("a render control counts every block visit and a set cancel stops the render") {
    const Volume vol = makeSphereVolume(96);
    for (bool keep : {false, true}) {
        Renderer renderer(vol);
        RenderControl control;
        RenderOptions o = options(30, 20);
        o.threads = 2;
        o.keep_surface_cells = keep;
        o.control = &control;
        const Image first = renderer.render(testTable(), o);
        CHECK(control.blocks_total.load() > 0);
        CHECK(control.blocks_done.load() == control.blocks_total.load());
        CHECK(control.fraction() == 1.0);
        control.cancel = true;
        CHECK_THROWS_AS(renderer.render(testTable(), o), RenderCancelled);
        // The Renderer stays usable, and its next image is the one a fresh renderer draws.
        control.cancel = false;
        o.view.azimuth_deg = 75;
        const Image next = renderer.render(testTable(), o);
        RenderOptions plain = o;
        plain.control = nullptr;
        plain.keep_surface_cells = false;
        CHECK(next.rgba == Renderer(vol).render(testTable(), plain).rgba);
        CHECK(first.width > 0);
    }
}

TEST_CASE("cancelling a render in flight stops it within a few blocks and leaves the renderer usable") {
    const Volume vol = makeSphereVolume(160);
    Renderer renderer(vol);
    RenderControl control;
    RenderOptions o = options(30, 20);
    o.threads = 2;
    o.view.scale = 3;
    o.keep_surface_cells = true;
    o.control = &control;
    // Cancelled as soon as it starts (before or while it collects the surface cells), then once its
    // traversal of the kept cells has begun.
    for (int attempt = 0; attempt < 2; ++attempt) {
        control.cancel = false;
        control.blocks_done = 0;
        std::atomic<bool> threw{false};
        std::thread render([&] {
            try {
                renderer.render(testTable(), o);
            } catch (const RenderCancelled&) {
                threw = true;
            }
        });
        if (attempt == 1) {
            while (control.blocks_done.load() == 0) std::this_thread::yield();
        }
        control.cancel = true;
        render.join();
        CHECK(threw.load());
        if (attempt == 1) CHECK(control.blocks_done.load() < control.blocks_total.load());
        if (attempt == 0) {
            control.cancel = false;
            renderer.render(testTable(), o);  // collects the cells for the second attempt
        }
    }
    control.cancel = false;
    RenderOptions plain = o;
    plain.control = nullptr;
    plain.keep_surface_cells = false;
    CHECK(renderer.render(testTable(), o).rgba == Renderer(vol).render(testTable(), plain).rgba);
}

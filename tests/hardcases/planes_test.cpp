// SPDX-License-Identifier: BSD-3-Clause
// Planes through voxel positions, near-degenerate gradients and an integer level l' equal to
// vertex values. The isosurface of a linear ramp at an integer isovalue runs
// exactly through sample positions and cell edges, where "x > iso is inside" decides every vertex;
// the renderer must agree with the reference ray caster there and stay finite.
#include <catch2/catch.hpp>

#include <cmath>
#include <cstdio>
#include <random>

#include "render/metrics/metrics.h"
#include "render/reference/reference.h"
#include "tests/hardcases/hardcase_support.h"

using namespace isoplane;
using namespace isoplane_hard;

namespace {

ImageMetrics againstReference(const Volume& vol, const RenderOptions& o, const Image& im) {
    ReferenceOptions ro;
    ro.iso = o.iso;
    ro.view = o.view;
    ro.rays = 2;
    ro.front_only = true;
    ro.threads = 2;
    return compareImages(renderReference(vol, ro), im);
}

}  // namespace

TEST_CASE("a ramp's level set through a plane of samples renders like the reference", "[hardcases][planes]") {
    // v = x at integer iso 5: the samples of x = 5 are exactly on the level (they count as below),
    // so the surface is the face x = 5 of the cells [5, 6]. Seen along +x (the bright side away
    // from the eye) it fills the whole image.
    OwnedVolume vol = makeVolume<uint8_t>({12, 10, 9}, [](size_t x, size_t, size_t) { return double(x); },
                                          ScalarType::UInt8);
    Renderer renderer(vol.volume);
    for (int r : {3, 4, 5, 8, 9})
        for (Method m : kMethods)
            for (QuantMode q : kQuantModes) {
                RenderOptions o = renderOptions(5.0, q);
                o.view.use_direction = true;
                o.view.direction = {1, 0, 0};
                RenderStats st;
                const Image im = renderer.render(table(r, m), o, &st);
                INFO("r " << r << " " << methodName(m) << " " << quantModeName(q));
                checkImage(im, "ramp face");
                CHECK(st.surface_cells == 9u * 8u);
                const ImageMetrics mm = againstReference(vol.volume, o, im);
                CHECK(mm.covered_reference == int64_t(im.width) * im.height);
                CHECK(mm.hole_pixels == 0);
                CHECK(mm.rgb_rmse < 0.02);
            }
}

TEST_CASE("a diagonal plane through vertices and edges matches the reference", "[hardcases][planes]") {
    // v = x + y + z at iso 40 passes through the samples with x + y + z = 40 and crosses cell edges
    // at their ends; seen along (1, 1, 1) and from an oblique view.
    OwnedVolume vol = makeVolume<uint8_t>({28, 28, 28}, [](size_t x, size_t y, size_t z) { return double(x + y + z); },
                                          ScalarType::UInt8);
    Renderer renderer(vol.volume);
    const uint64_t cells = countSurfaceCells(vol.volume, 40.0);
    CHECK(cells > 0);
    for (int r : {3, 5, 8})
        for (QuantMode q : kQuantModes)
            for (int view = 0; view < 2; ++view) {
                RenderOptions o = renderOptions(40.0, q, 210, 30);
                o.skip = false;  // every surface cell counted
                if (view == 0) {
                    o.view.use_direction = true;
                    o.view.direction = {1, 1, 1};
                }
                RenderStats st;
                const Image im = renderer.render(table(r, Method::EdgeCrossings), o, &st);
                INFO("r " << r << " " << quantModeName(q) << " view " << view);
                checkImage(im, "diagonal plane");
                CHECK(st.surface_cells == cells);
                const ImageMetrics mm = againstReference(vol.volume, o, im);
                std::printf("diagonal r %d %s view %d: psnr %.2f holes %lld mismatch %lld of %lld\n", r,
                            quantModeName(q), view, mm.psnr, (long long)mm.hole_pixels,
                            (long long)mm.silhouette_mismatch, (long long)mm.covered_reference);
                CHECK(mm.covered_reference > 100);
                // The mismatch lies along the outline (the plane's cut by the volume's box), where
                // the reference's k x k coverage and the footprints' differ by up to half a pixel.
                CHECK(mm.silhouette_mismatch < mm.covered_reference / 10);
                CHECK(mm.psnr > 20.0);
            }
}

TEST_CASE("near-degenerate gradients give the image of the exact ramp", "[hardcases][planes]") {
    // f = x + 1e-9 (y + z) in float64, iso 5.5: the tiny components must not turn into NaN or
    // wild normals; after quantization the tuples are those of f = x, so the images are equal.
    // A ramp scaled by 1e-12 keeps the same cell-mode image (cell quantization is scale-free).
    OwnedVolume exact = makeVolume<double>({12, 11, 10}, [](size_t x, size_t, size_t) { return double(x); },
                                           ScalarType::Float64);
    OwnedVolume tilted = makeVolume<double>({12, 11, 10}, [](size_t x, size_t y, size_t z) {
        return double(x) + 1e-9 * double(y + z);
    }, ScalarType::Float64);
    OwnedVolume tiny = makeVolume<double>({12, 11, 10}, [](size_t x, size_t, size_t) { return 1.0 + 1e-12 * double(x); },
                                          ScalarType::Float64);
    Renderer re(exact.volume), rt(tilted.volume), rs(tiny.volume);
    for (Method m : kMethods)
        for (QuantMode q : kQuantModes) {
            RenderOptions o = renderOptions(5.5, q, 160, 25);
            const Image a = re.render(table(8, m), o);
            const Image b = rt.render(table(8, m), o);
            INFO(methodName(m) << " " << quantModeName(q));
            checkImage(a, "ramp");
            checkImage(b, "tilted ramp");
            CHECK(alphaSum(a) > 50);
            CHECK(a.rgba == b.rgba);
            RenderOptions os = o;
            os.iso = 1.0 + 5.5e-12;
            const Image c = rs.render(table(8, m), os);
            checkImage(c, "ramp scaled by 1e-12");
            if (q == QuantMode::Cell) CHECK(a.rgba == c.rgba);
            else CHECK(alphaSum(c) > 0);  // clamp/scale: a valid, binary-looking image
        }
    // The same ramp with iso on the sample plane x = 5 and the tilt pushing those samples above
    // it: the surface moves into the cells [4, 5] but the picture stays the plane.
    for (QuantMode q : kQuantModes) {
        RenderOptions o = renderOptions(5.0, q);
        o.skip = false;
        o.view.use_direction = true;
        o.view.direction = {1, 0.2, 0.1};
        RenderStats sa, sb;
        const Image a = re.render(table(8, Method::EdgeCrossings), o, &sa);
        const Image b = rt.render(table(8, Method::EdgeCrossings), o, &sb);
        INFO(quantModeName(q));
        checkImage(a, "ramp");
        checkImage(b, "tilted ramp");
        CHECK(sa.surface_cells == countSurfaceCells(exact.volume, 5.0));
        CHECK(sb.surface_cells == countSurfaceCells(tilted.volume, 5.0));
        // The level moves into the cells [4, 5] (plus the one cell of [5, 6] whose corner (5, 0, 0)
        // is still exactly 5).
        CHECK(sb.surface_cells == sa.surface_cells + 1);
        CHECK(std::fabs(alphaSum(a) - alphaSum(b)) < 0.05 * alphaSum(a));
    }
}

TEST_CASE("integer levels at odd r: vertices equal to l' count as below", "[hardcases][planes]") {
    std::mt19937 rng(7);
    for (int r : {3, 5, 7, 9}) {
        const int level = (r - 1) / 2;
        for (Method m : kMethods) {
            const Table& t = table(r, m);
            int bad = 0;
            for (int k = 0; k < 20000; ++k) {
                uint8_t v[8];
                // Half the vertices at the level, the rest anywhere.
                for (int i = 0; i < 8; ++i) v[i] = uint8_t((rng() & 1) ? level : int(rng() % unsigned(r)));
                bool above = false, below = false;
                for (int i = 0; i < 8; ++i) (v[i] > level ? above : below) = true;
                const LookupResult res = t.lookupFull(v);
                const bool empty = (res.flags & kFlagEmpty) != 0;
                const Isoplane& p = res.plane;
                bool ok = empty == !(above && below);
                ok = ok && std::isfinite(p.area) && p.area >= 0 && p.area <= std::sqrt(2.0) + 1e-5;
                for (float c : p.normal) ok = ok && std::isfinite(c);
                if (empty) ok = ok && p.area == 0;
                if (!ok) ++bad;
            }
            INFO("r " << r << " " << methodName(m));
            CHECK(bad == 0);
            // All at the level but one vertex one step above: straddles, a small corner plane.
            uint8_t v[8] = {uint8_t(level), uint8_t(level), uint8_t(level), uint8_t(level),
                            uint8_t(level), uint8_t(level), uint8_t(level), uint8_t(level + 1)};
            CHECK((t.lookupFull(v).flags & kFlagEmpty) == 0);
            for (uint8_t& x : v) x = uint8_t(level);
            CHECK((t.lookupFull(v).flags & kFlagEmpty) != 0);
        }
    }
    // A volume with many samples exactly at an integer iso, rendered at odd r in clamp mode (step 1
    // puts those samples on l' exactly): surface cells are the direct count, and the picture
    // matches the reference's coverage.
    const size_t n = 40;
    OwnedVolume vol = makeVolume<uint8_t>({n, n, n}, [n](size_t x, size_t y, size_t z) {
        const double c = (n - 1) / 2.0, d = std::sqrt((x - c) * (x - c) + (y - c) * (y - c) + (z - c) * (z - c));
        return std::fmin(255.0, std::fmax(0.0, std::round(128.0 - (d - 12.0) * 2.0)));
    }, ScalarType::UInt8);
    const uint64_t cells = countSurfaceCells(vol.volume, 128.0);
    Renderer renderer(vol.volume);
    for (int r : {3, 5, 7, 9})
        for (QuantMode q : kQuantModes) {
            RenderOptions o = renderOptions(128.0, q);
            o.skip = false;  // every surface cell counted (occluded blocks are not)
            RenderStats st;
            const Image im = renderer.render(table(r, Method::EdgeCrossings), o, &st);
            INFO("r " << r << " " << quantModeName(q));
            checkImage(im, "integer level");
            CHECK(st.surface_cells == cells);
            const ImageMetrics mm = againstReference(vol.volume, o, im);
            std::printf("integer level r %d %s: psnr %.2f, covered %lld vs %lld\n", r, quantModeName(q), mm.psnr,
                        (long long)mm.covered_test, (long long)mm.covered_reference);
            CHECK(std::fabs(double(mm.covered_test - mm.covered_reference)) < 0.05 * double(mm.covered_reference));
            // Measured 34.2..34.8 dB for r 3..9 in every mode; 2 dB below the worst.
            CHECK(mm.psnr > 32.0);
        }
}

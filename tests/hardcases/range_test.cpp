// SPDX-License-Identifier: BSD-3-Clause
// r = 10 everywhere and thin structures: the largest range with every method and
// quantization mode, on the built-in sphere (coverage against the disc) and the float
// Marschner-Lobb volume, and the stent's struts at isovalue 800.
#include <catch2/catch.hpp>

#include <cmath>
#include <cstdio>
#include <sys/stat.h>

#include "formats/volume/builtin.h"
#include "render/metrics/metrics.h"
#include "render/reference/reference.h"
#include "tests/hardcases/hardcase_support.h"
#include "tests/skip.h"

using namespace isoplane;
using namespace isoplane_hard;

TEST_CASE("r = 10 renders the sphere with every method and mode", "[hardcases][range]") {
    const size_t n = 64;
    const Volume vol = makeSphereVolume(n);
    const double disc = 3.14159265358979323846 * sphereRadius(n) * sphereRadius(n);  // pixel size 1
    Renderer renderer(vol);
    for (Method m : kMethods)
        for (QuantMode q : kQuantModes) {
            RenderOptions o = renderOptions(kSphereLevel, q);
            o.skip = false;  // every surface cell counted (occluded blocks are not)
            RenderStats st;
            const Image im = renderer.render(table(10, m), o, &st);
            const double rel = alphaSum(im) / disc - 1;
            INFO(methodName(m) << " " << quantModeName(q) << ": coverage error " << rel);
            std::printf("r10 sphere %s %s: coverage %+.4f\n", methodName(m), quantModeName(q), rel);
            checkImage(im, "r = 10 sphere");
            CHECK(st.surface_cells == countSurfaceCells(vol, kSphereLevel));
            // The bounds of tests/render (docs/design/renderer.md): 'add' leaves interior pixels a little
            // short of 1, the silhouette adds +-half a pixel of perimeter. Clamp mode with step 1
            // makes this 32-units-per-voxel ramp nearly binary, where all-voxels loses most
            // (measured -5.1 %).
            CHECK(rel > -0.07);
            CHECK(rel < 0.02);
        }
}

TEST_CASE("r = 10 renders the float Marschner-Lobb volume with every method and mode", "[hardcases][range]") {
    const Volume vol = makeMarschnerLobbVolume(40);
    Renderer renderer(vol);
    const uint64_t cells = countSurfaceCells(vol, kMarschnerLobbLevel);
    ReferenceOptions ro;
    ro.iso = kMarschnerLobbLevel;
    ro.rays = 2;
    ro.front_only = true;
    ro.threads = 2;
    const Image ref = renderReference(vol, ro);
    for (Method m : kMethods)
        for (QuantMode q : kQuantModes) {
            RenderOptions o = renderOptions(kMarschnerLobbLevel, q);
            o.clamp_step = 0.02;
            o.skip = false;
            RenderStats st;
            const Image im = renderer.render(table(10, m), o, &st);
            INFO(methodName(m) << " " << quantModeName(q));
            checkImage(im, "r = 10 Marschner-Lobb");
            CHECK(st.surface_cells == cells);
            const ImageMetrics mm = compareImages(ref, im);
            std::printf("r10 Marschner-Lobb %s %s: covered %lld of %lld, psnr %.2f\n", methodName(m), quantModeName(q),
                        (long long)mm.covered_test, (long long)mm.covered_reference, mm.psnr);
            CHECK(mm.covered_reference > 500);
            CHECK(std::fabs(double(mm.covered_test - mm.covered_reference)) < 0.1 * double(mm.covered_reference));
        }
}

TEST_CASE("thin structures: the stent's struts at isovalue 800", "[hardcases][range]") {
    const std::string path = std::string(ISOPLANE_SHARED_DATA) + "/stent/stent.nhdr";
    if (!isoplane_test::skipUnlessPresent(path)) return;
    const Volume vol = loadVolume(path);
    Renderer renderer(vol);
    // The reference's coverage of the struts (k = 1, front faces only, as isorender culls).
    ReferenceOptions ro;
    ro.iso = 800;
    ro.rays = 1;
    ro.front_only = true;
    ro.threads = 2;
    const Image ref = renderReference(vol, ro);
    const uint64_t cells = countSurfaceCells(vol, 800);
    CHECK(cells > 30000);  // about the README's 33,688 (which counts values equal to 800 as inside)
    for (int r : {4, 8, 10})
        for (QuantMode q : kQuantModes) {
            RenderStats st;
            RenderOptions o = renderOptions(800, q);
            o.skip = false;
            const Image im = renderer.render(table(r, Method::EdgeCrossings), o, &st);
            INFO("r " << r << " " << quantModeName(q));
            checkImage(im, "stent");
            CHECK(st.surface_cells == cells);
            const ImageMetrics m = compareImages(ref, im);
            std::printf("stent r %d %s: covered %lld of the reference's %lld, holes %lld\n", r, quantModeName(q),
                        (long long)m.covered_test, (long long)m.covered_reference, (long long)m.hole_pixels);
            // Struts one or two voxels thick: a per-cell plane still covers nearly all their
            // pixels. Measured (r 4, 8, 10 x cell, scale, clamp): holes 45..102 of the reference's
            // 3664 pixels (at most 2.8 %), coverage 7..11 % above the reference's (the planes
            // overhang the thin struts). The bounds leave about a third more than the worst.
            CHECK(m.hole_pixels < 0.04 * double(m.covered_reference));
            CHECK(std::fabs(double(m.covered_test - m.covered_reference)) < 0.15 * double(m.covered_reference));
        }
}

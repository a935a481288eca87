// SPDX-License-Identifier: BSD-3-Clause
// Small golden images: what a user sees for five scenes, pixel for pixel. Each scene is
// rendered here and compared, as 8-bit RGBA (what isorender writes to a PNG), with its image in
// tests/render/golden/. The renderer is deterministic (one global compositing order, no fused
// multiply-adds, the same image for any thread count), so on the project's compiler the images
// are equal; the tolerance only forgives a last-bit difference of another compiler's libm:
// no channel off by more than 1 of 255, and at most 0.1 % of the pixels off by 1.
//
// A change that is meant to change the pictures: look at the new images (written next to the
// test's working folder as <name>.actual.png on failure), then regenerate the goldens with
//   ISOPLANE_UPDATE_GOLDEN=1 build/bin/render_golden_test
// and commit them with the change that explains them.
#include <catch2/catch.hpp>

#include <cstdlib>
#include <string>

#include "formats/image/image_io.h"
#include "formats/volume/builtin.h"
#include "render/renderer.h"
#include "tests/render/ball_volume.h"
#include "tests/render/test_tables.h"
#include "tests/test_util.h"

using namespace isoplane;

namespace {

const std::string kGoldenDir = std::string(ISOPLANE_SOURCE_DIR) + "/tests/render/golden/";

// The image as its 8-bit PNG holds it (straight alpha, rounded), back in float.
Image asPng8(const Image& im, const std::string& path) {
    writePng(path, im, 8);
    return readPng(path);
}

struct Difference {
    int max_levels = 0;      // the largest channel difference, in 1/255 steps
    size_t pixels_off = 0;   // pixels with some channel off by at least one step
};

Difference compare(const Image& a, const Image& b) {
    Difference d;
    for (size_t p = 0; p < a.rgba.size() / 4; ++p) {
        int worst = 0;
        for (int c = 0; c < 4; ++c) {
            const int levels = int(std::lround(std::fabs(a.rgba[4 * p + c] - b.rgba[4 * p + c]) * 255.0f));
            worst = std::max(worst, levels);
        }
        d.max_levels = std::max(d.max_levels, worst);
        d.pixels_off += worst > 0;
    }
    return d;
}

void checkGolden(const std::string& name, const Image& rendered) {
    const std::string golden = kGoldenDir + name + ".png";
    if (const char* update = std::getenv("ISOPLANE_UPDATE_GOLDEN"); update && *update == '1') {
        writePng(golden, rendered, 8);
        WARN("wrote " << golden);
    }
    const std::string actual = name + ".actual.png";
    const Image im = asPng8(rendered, actual);
    const Image expected = readPng(golden);
    INFO(name << ": compare " << golden << " with " << actual);
    REQUIRE(im.width == expected.width);
    REQUIRE(im.height == expected.height);
    const Difference d = compare(expected, im);
    INFO(d.pixels_off << " of " << im.width * im.height << " pixels differ, by up to " << d.max_levels << "/255");
    CHECK(d.max_levels <= 1);
    CHECK(double(d.pixels_off) <= 0.001 * double(im.width) * double(im.height));
    if (d.pixels_off == 0) std::remove(actual.c_str());
}

RenderOptions view(double iso, double azimuth, double elevation) {
    RenderOptions o;
    o.iso = iso;
    o.view.azimuth_deg = azimuth;
    o.view.elevation_deg = elevation;
    o.view.scale = 2;
    o.threads = 2;
    return o;
}

}  // namespace

TEST_CASE("golden: the corner ball from azimuth 30, elevation 20, the default pipeline") {
    Renderer renderer(isoplane_test::cornerBallVolume());
    checkGolden("corner-ball-30-20", renderer.render(testTable(), view(isoplane_test::kBallLevel, 30, 20)));
}

TEST_CASE("golden: the paper's sphere (builtin:sphere:64) with the paper's renderer") {
    const Volume sphere = makeSphereVolume(64);
    Renderer renderer(sphere);
    RenderOptions o = view(kSphereLevel, 30, 20);
    o.composite = CompositeMode::Add;
    o.normals = NormalSource::Table;
    checkGolden("sphere64-paper-30-20", renderer.render(testTable(), o));
}

TEST_CASE("golden: the sphere at the integer isovalue 128 in clamp mode, where every sample falls on a half step") {
    // With step 1 and the level 3.5, t = 3.5 + (x - 128) is a half-integer for every integer
    // sample: the rounding direction of quantize.h decides every quantized value.
    const Volume sphere = makeSphereVolume(64);
    Renderer renderer(sphere);
    RenderOptions o = view(128, 30, 20);
    o.quant = QuantMode::Clamp;
    checkGolden("sphere64-clamp-iso128-30-20", renderer.render(testTable(), o));
}

TEST_CASE("golden: Marschner-Lobb (builtin:marschner-lobb:40) from above, the default pipeline") {
    const Volume ml = makeMarschnerLobbVolume(40);
    Renderer renderer(ml);
    checkGolden("marschner-lobb40-30-60", renderer.render(testTable(), view(NAN, 30, 60)));
}

TEST_CASE("golden: Marschner-Lobb (builtin:marschner-lobb:40) through a perspective eye, the default pipeline") {
    const Volume ml = makeMarschnerLobbVolume(40);
    Renderer renderer(ml);
    RenderOptions o;
    o.threads = 2;
    o.view.perspective = true;
    o.view.eye = {70, 55, 60};
    o.view.look_at = {19.5, 19.5, 19.5};
    o.view.fov_deg = 45;
    o.view.width = o.view.height = 160;
    checkGolden("marschner-lobb40-perspective", renderer.render(testTable(), o));
}

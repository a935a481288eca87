// SPDX-License-Identifier: BSD-3-Clause
// The renderer with a perspective camera (render/camera/perspective.h): a far eye with a narrow
// field of view gives nearly the orthographic image; the image does not depend on the threads;
// an eye inside the sphere sees its inside on every pixel; what the renderer does not draw with a
// perspective camera is refused.
#include <catch2/catch.hpp>

#include <cmath>
#include <cstring>

#include "formats/volume/builtin.h"
#include "render/metrics/metrics.h"
#include "render/renderer.h"
#include "tests/render/same_image.h"
#include "tests/render/test_tables.h"

using namespace isoplane;

namespace {

RenderOptions perspectiveAt(std::array<double, 3> eye, std::array<double, 3> look_at, double fov, int side) {
    RenderOptions opt;
    opt.iso = 0.5;
    opt.threads = 2;
    opt.view.perspective = true;
    opt.view.eye = eye;
    opt.view.look_at = look_at;
    opt.view.fov_deg = fov;
    opt.view.width = opt.view.height = side;
    return opt;
}

}  // namespace

TEST_CASE("a far perspective eye with a narrow field of view approaches the orthographic image") {
    const Table& table = testTable(8);
    const Volume volume = makeSphereVolume(64);
    Renderer renderer(volume);
    const int side = 160;
    RenderOptions ortho;
    ortho.iso = 0.5;
    ortho.threads = 2;
    ortho.view.use_direction = true;
    ortho.view.direction = {-0.8, -0.5, -0.33};
    ortho.view.width = ortho.view.height = side;
    const Image reference = renderer.render(table, ortho);
    // The orthographic pixel size, from the box's extent fitted into the image.
    const Camera cam = makeCamera(ortho.view, {64, 64, 64}, {1, 1, 1});
    const double len = std::sqrt(0.8 * 0.8 + 0.5 * 0.5 + 0.33 * 0.33), distance = 20000;
    const std::array<double, 3> centre{31.5, 31.5, 31.5};
    std::array<double, 3> eye;
    for (int a = 0; a < 3; ++a) eye[a] = centre[a] - distance * ortho.view.direction[a] / len;
    const double fov = 2 * std::atan(cam.pixel_size * side / (2 * distance)) * 180 / 3.14159265358979323846;
    RenderStats st;
    const Image far = renderer.render(table, perspectiveAt(eye, centre, fov, side), &st);
    const ImageMetrics m = compareImages(reference, far);
    INFO("PSNR " << m.psnr << " dB, SSIM " << m.ssim << ", silhouette mismatch " << m.silhouette_mismatch);
    CHECK(m.psnr > 40);
    CHECK(m.ssim > 0.99);
    CHECK(st.cells_composited > 0);
}

TEST_CASE("a perspective image does not depend on the number of threads") {
    const Table& table = testTable(8);
    const Volume volume = makeSphereVolume(96);
    Renderer renderer(volume);
    for (const auto& eye : {std::array<double, 3>{200, 150, 120}, std::array<double, 3>{60, 50, 40}}) {
        RenderOptions opt = perspectiveAt(eye, {47.5, 47.5, 47.5}, 60, 200);
        opt.threads = 1;
        const Image one = renderer.render(table, opt);
        for (int threads : {2, 3, 7}) {
            opt.threads = threads;
            CHECK(sameImage(one, renderer.render(table, opt)));
        }
        opt.skip = false;
        CHECK(sameImage(one, renderer.render(table, opt)));
    }
}

TEST_CASE("an eye inside the sphere sees its inside on every pixel") {
    const Table& table = testTable(8);
    const Volume volume = makeSphereVolume(64);
    Renderer renderer(volume);
    // The sphere touches the volume's faces, which cut holes at their centres: look between them.
    for (const auto& look : {std::array<double, 3>{63, 63, 63}, std::array<double, 3>{0, 63, 0}}) {
        RenderStats st;
        const Image image = renderer.render(table, perspectiveAt({31.5, 31.5, 31.5}, look, 40, 128), &st);
        size_t opaque = 0;
        for (size_t p = 0; p < size_t(image.width) * image.height; ++p) opaque += image.rgba[4 * p + 3] == 1.0f;
        CHECK(opaque == size_t(image.width) * image.height);
        CHECK(st.cells_composited > 0);
    }
}

TEST_CASE("the renderer refuses what it does not draw with a perspective camera") {
    const Table& table = testTable(8);
    const Volume volume = makeSphereVolume(32);
    Renderer renderer(volume);
    RenderOptions opt = perspectiveAt({100, 100, 100}, {15.5, 15.5, 15.5}, 40, 64);
    opt.composite = CompositeMode::Add;
    CHECK_THROWS_WITH(renderer.render(table, opt), Catch::Contains("coverage"));
    opt.composite = CompositeMode::Coverage;
    opt.view.fov_deg = 175;
    CHECK_THROWS_WITH(renderer.render(table, opt), Catch::Contains("field of view"));
    opt.view.fov_deg = 40;
    opt.view.look_at = opt.view.eye;
    CHECK_THROWS_WITH(renderer.render(table, opt), Catch::Contains("must differ"));
}

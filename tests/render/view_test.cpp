// SPDX-License-Identifier: BSD-3-Clause
// Orthographic camera (render/view.h) and shading (render/shading.h).
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <vector>

#include "render/shading.h"
#include "render/view.h"
#include "runtime/isoplane.h"

using namespace isoplane;

namespace {
double dot(const std::array<double, 3>& a, const std::array<double, 3>& b) {
    return a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
}
}  // namespace

TEST_CASE("face-on view of a cube: one pixel per voxel spacing, image just covers it") {
    ViewSpec spec;
    spec.use_direction = true;
    spec.direction = {0, 0, -5};
    const Camera cam = makeCamera(spec, {256, 128, 64}, {1, 1, 1});
    CHECK(cam.width == 255);
    CHECK(cam.height == 127);
    CHECK(cam.d[2] == -1.0);
    CHECK(std::fabs(dot(cam.u, cam.v)) < 1e-12);
    CHECK(std::fabs(dot(cam.u, cam.d)) < 1e-12);
    // Corner (0,0,0) and (255,127,0) map to opposite image corners.
    const double a = cam.px({0, 0, 0}), b = cam.px({255, 127, 0});
    CHECK(std::min(a, b) == Approx(0).margin(1e-9));
    CHECK(std::max(a, b) == Approx(255).margin(1e-9));
    spec.scale = 2;
    CHECK(makeCamera(spec, {256, 128, 64}, {1, 1, 1}).width == 510);
}

TEST_CASE("azimuth and elevation put the eye at (cos e cos a, cos e sin a, sin e)") {
    ViewSpec spec;
    spec.azimuth_deg = 90;
    spec.elevation_deg = 0;
    const Camera cam = makeCamera(spec, {10, 10, 10}, {1, 1, 1});
    CHECK(cam.d[0] == Approx(0).margin(1e-12));
    CHECK(cam.d[1] == Approx(-1));
    // u = d x z, v = d x u points down the screen: world +z is up, i.e. towards row 0.
    CHECK(cam.v[2] == Approx(-1));
    const std::array<double, 3> top{5, 5, 9}, bottom{5, 5, 0};
    CHECK(cam.py(top) < cam.py(bottom));
}

TEST_CASE("the image is right-handed: image right x image down = into the screen") {
    // Eye at +x (azimuth 0), world up +z: a viewer sees +y to the right and +z up, as VTK and
    // ParaView show the "-X" view; a mirrored image would put +y on the left.
    ViewSpec spec;
    spec.azimuth_deg = 0;
    spec.elevation_deg = 0;
    const Camera side = makeCamera(spec, {10, 10, 10}, {1, 1, 1});
    CHECK(side.px({5, 9, 5}) > side.px({5, 0, 5}));  // +y to the right
    CHECK(side.py({5, 5, 9}) < side.py({5, 5, 0}));  // +z up
    // From +z (elevation 90, world up then +y): +x to the right, +y up.
    spec.elevation_deg = 90;
    const Camera top = makeCamera(spec, {10, 10, 10}, {1, 1, 1});
    CHECK(top.px({9, 5, 5}) > top.px({0, 5, 5}));
    CHECK(top.py({5, 9, 5}) < top.py({5, 0, 5}));
    // Every view: u x v = d (column, row and depth axes form a right-handed frame).
    for (double az : {0.0, 30.0, 135.0, 270.0})
        for (double el : {-90.0, -40.0, 0.0, 20.0, 89.0, 90.0}) {
            spec.azimuth_deg = az;
            spec.elevation_deg = el;
            const Camera cam = makeCamera(spec, {10, 10, 10}, {1, 1, 1});
            const std::array<double, 3> uxv{cam.u[1] * cam.v[2] - cam.u[2] * cam.v[1],
                                            cam.u[2] * cam.v[0] - cam.u[0] * cam.v[2],
                                            cam.u[0] * cam.v[1] - cam.u[1] * cam.v[0]};
            INFO("azimuth " << az << ", elevation " << el);
            CHECK(dot(uxv, cam.d) == Approx(1).margin(1e-9));
        }
}

TEST_CASE("bad views are errors") {
    ViewSpec spec;
    spec.use_direction = true;
    spec.direction = {0, 0, 0};
    CHECK_THROWS_AS(makeCamera(spec, {4, 4, 4}, {1, 1, 1}), Error);
    spec.direction = {0, 0, 1};
    spec.scale = 0;
    CHECK_THROWS_AS(makeCamera(spec, {4, 4, 4}, {1, 1, 1}), Error);
    spec.scale = 1e4;
    CHECK_THROWS_AS(makeCamera(spec, {100, 100, 100}, {1, 1, 1}), Error);
    ViewSpec angles;
    angles.azimuth_deg = NAN;
    CHECK_THROWS_AS(makeCamera(angles, {4, 4, 4}, {1, 1, 1}), Error);
}

TEST_CASE("Blinn-Phong shading: ambient only from behind, brightest facing the headlight") {
    Lighting l;
    const std::array<double, 3> d{0, 0, -1};
    const auto facing = shade(l, {0, 0, 1}, d);
    const auto away = shade(l, {0, 0, -1}, d);
    const auto oblique = shade(l, {0, std::sqrt(0.5), std::sqrt(0.5)}, d);
    for (int c = 0; c < 3; ++c) {
        CHECK(away[c] == Approx(l.ambient * l.surface[c]));
        CHECK(facing[c] == Approx(std::min(1.0, l.ambient * l.surface[c] + l.diffuse * l.surface[c] + l.specular)));
        CHECK(oblique[c] < facing[c]);
        CHECK(oblique[c] > away[c]);
    }
}

namespace {
// The pixel range [lo, hi] the 8 corner samples of a dims / spacing box project to.
struct Span {
    double u0 = HUGE_VAL, u1 = -HUGE_VAL, v0 = HUGE_VAL, v1 = -HUGE_VAL;
};
Span cornerSpan(const Camera& cam, const std::array<size_t, 3>& dims, const std::array<double, 3>& s) {
    Span out;
    for (int i = 0; i < 8; ++i) {
        const std::array<double, 3> p{((i >> 2) & 1) * double(dims[0] - 1) * s[0], ((i >> 1) & 1) * double(dims[1] - 1) * s[1],
                                      (i & 1) * double(dims[2] - 1) * s[2]};
        out.u0 = std::fmin(out.u0, cam.px(p)), out.u1 = std::fmax(out.u1, cam.px(p));
        out.v0 = std::fmin(out.v0, cam.py(p)), out.v1 = std::fmax(out.v1, cam.py(p));
    }
    return out;
}
}  // namespace

TEST_CASE("a requested size gives exactly that image, the box fitted into it and centred") {
    const std::array<size_t, 3> dims{256, 128, 64};
    const std::array<double, 3> spacing{1, 1.5, 2};
    for (const std::array<int, 2> size : {std::array<int, 2>{640, 480}, {100, 400}, {1, 1}}) {
        ViewSpec spec;
        spec.width = size[0], spec.height = size[1];
        spec.scale = 7;  // ignored with a size
        const Camera cam = makeCamera(spec, dims, spacing);
        CHECK(cam.width == size[0]);
        CHECK(cam.height == size[1]);
        const Span s = cornerSpan(cam, dims, spacing);
        CHECK(s.u0 >= -1e-9);
        CHECK(s.v0 >= -1e-9);
        CHECK(s.u1 <= size[0] + 1e-9);
        CHECK(s.v1 <= size[1] + 1e-9);
        // Fitted: the box touches two opposite sides of the image, and it is centred.
        const bool fills_width = std::fabs(s.u1 - s.u0 - size[0]) < 1e-6, fills_height = std::fabs(s.v1 - s.v0 - size[1]) < 1e-6;
        CHECK((fills_width || fills_height));
        CHECK(s.u0 == Approx(size[0] - s.u1).margin(1e-6));
        CHECK(s.v0 == Approx(size[1] - s.v1).margin(1e-6));
    }
    ViewSpec half;
    half.width = 640;
    CHECK_THROWS_WITH(makeCamera(half, dims, spacing), Catch::Contains("both a width and a height"));
    half.height = 40000;
    CHECK_THROWS_WITH(makeCamera(half, dims, spacing), Catch::Contains("exceeds the limit"));
}

TEST_CASE("framing the bounding sphere gives every view the same size, the box inside it") {
    const std::array<size_t, 3> dims{256, 128, 64};
    const std::array<double, 3> spacing{1, 1, 2};
    int width = -1, height = -1;
    std::vector<int> box_widths;
    for (int k = 0; k < 8; ++k) {
        ViewSpec spec;
        spec.framing = ViewSpec::Framing::Sphere;
        spec.azimuth_deg = 45.0 * k + 10, spec.elevation_deg = 20 + 5 * k;
        const Camera cam = makeCamera(spec, dims, spacing);
        if (k == 0) width = cam.width, height = cam.height;
        CHECK(cam.width == width);
        CHECK(cam.height == height);
        const Span s = cornerSpan(cam, dims, spacing);
        CHECK(s.u0 >= -1e-9);
        CHECK(s.v0 >= -1e-9);
        CHECK(s.u1 <= cam.width + 1e-9);
        CHECK(s.v1 <= cam.height + 1e-9);
        spec.framing = ViewSpec::Framing::Box;
        box_widths.push_back(makeCamera(spec, dims, spacing).width);
    }
    // The diameter of the sphere through the corners, in pixels of one voxel spacing: ceil(|box|).
    CHECK(width == int(std::ceil(std::sqrt(255.0 * 255 + 127.0 * 127 + 126.0 * 126) - 1e-9)));
    CHECK(width == height);
    // The box framing of the same views does change size (what the sphere framing is for).
    CHECK(*std::min_element(box_widths.begin(), box_widths.end()) < *std::max_element(box_widths.begin(), box_widths.end()));
}

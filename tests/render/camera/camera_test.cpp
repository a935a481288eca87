// SPDX-License-Identifier: BSD-3-Clause
// Orthographic camera (render/camera/camera.h) and shading (render/shading.h).
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <random>
#include <utility>
#include <vector>

#include "render/camera/camera.h"
#include "render/shading.h"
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

namespace {

// The world boxes of an n[0] x n[1] x n[2] grid of boxes of size box (world units), visited in
// GridOrder: each box's visit index.
struct BoxGrid {
    std::array<size_t, 3> n;
    std::array<double, 3> box;
    std::vector<size_t> visit;  // by index x + n0 (y + n1 z)
    BoxGrid(const std::array<size_t, 3>& n_, const std::array<double, 3>& box_, const GridOrder& order)
        : n(n_), box(box_), visit(n_[0] * n_[1] * n_[2]) {
        size_t k = 0;
        for (size_t kz = 0; kz < n[2]; ++kz)
            for (size_t ky = 0; ky < n[1]; ++ky)
                for (size_t kx = 0; kx < n[0]; ++kx) {
                    const size_t x = order.at(0, kx, n[0]), y = order.at(1, ky, n[1]), z = order.at(2, kz, n[2]);
                    visit[x + n[0] * (y + n[1] * z)] = k++;
                }
    }
};

// Where the ray o + t d enters and leaves the box [lo, hi]; false when it misses or only grazes it.
bool rayBox(const std::array<double, 3>& o, const std::array<double, 3>& d, const std::array<double, 3>& lo,
            const std::array<double, 3>& hi, double* t_in, double* t_out) {
    double t0 = -HUGE_VAL, t1 = HUGE_VAL;
    for (int a = 0; a < 3; ++a) {
        if (d[a] == 0) {
            if (o[a] <= lo[a] || o[a] >= hi[a]) return false;
            continue;
        }
        double ta = (lo[a] - o[a]) / d[a], tb = (hi[a] - o[a]) / d[a];
        if (ta > tb) std::swap(ta, tb);
        t0 = std::max(t0, ta);
        t1 = std::min(t1, tb);
    }
    *t_in = t0, *t_out = t1;
    return t1 > t0 + 1e-9;
}

}  // namespace

TEST_CASE("the visibility order meets the boxes on every ray front to back, for any direction") {
    std::mt19937 rng(2026);
    std::uniform_real_distribution<double> u(-1, 1), unit(0, 1);
    const std::array<size_t, 3> n{5, 4, 6};
    int rays_checked = 0;
    for (int view = 0; view < 60; ++view) {
        ViewSpec spec;
        spec.use_direction = true;
        spec.direction = {u(rng), u(rng), u(rng)};
        if (view % 5 == 0) spec.direction[size_t(view / 5 % 3)] = 0;  // a component of 0: either way
        const std::array<double, 3> spacing{0.5 + unit(rng), 0.5 + unit(rng), 0.5 + 2 * unit(rng)};
        const Camera cam = makeCamera(spec, {41, 33, 49}, spacing);
        const std::array<double, 3> box{8 * spacing[0], 8 * spacing[1], 8 * spacing[2]};
        const BoxGrid grid(n, box, visibilityOrder(cam));
        const std::array<double, 3>& d = cam.d;
        for (int ray = 0; ray < 200; ++ray) {
            // A ray through a random point of the grid's box, from far in front.
            std::array<double, 3> o;
            for (int a = 0; a < 3; ++a) o[a] = unit(rng) * double(n[a]) * box[a] - 1000 * d[a];
            std::vector<std::pair<size_t, double>> hits;  // visit index, entry
            for (size_t z = 0; z < n[2]; ++z)
                for (size_t y = 0; y < n[1]; ++y)
                    for (size_t x = 0; x < n[0]; ++x) {
                        const std::array<double, 3> lo{x * box[0], y * box[1], z * box[2]};
                        const std::array<double, 3> hi{lo[0] + box[0], lo[1] + box[1], lo[2] + box[2]};
                        double t_in, t_out;
                        if (rayBox(o, d, lo, hi, &t_in, &t_out))
                            hits.push_back({grid.visit[x + n[0] * (y + n[1] * z)], t_in});
                    }
            std::sort(hits.begin(), hits.end());
            for (size_t i = 1; i < hits.size(); ++i) {
                INFO("view " << view << " d = (" << d[0] << ", " << d[1] << ", " << d[2] << ")");
                REQUIRE(hits[i].second >= hits[i - 1].second - 1e-9);
            }
            rays_checked += hits.size() > 1;
        }
    }
    CHECK(rays_checked > 5000);
}

TEST_CASE("the orthographic camera has one view direction for every block") {
    ViewSpec spec;
    spec.azimuth_deg = 123;
    spec.elevation_deg = -41;
    const Camera cam = makeCamera(spec, {30, 20, 10}, {1, 2, 3});
    for (const auto& lo : {std::array<double, 3>{0, 0, 0}, std::array<double, 3>{10, 5, 2}})
        CHECK(viewDirection(cam, lo, {lo[0] + 8, lo[1] + 16, lo[2] + 24}) == cam.d);
    const GridOrder order = visibilityOrder(cam);
    for (int a = 0; a < 3; ++a) CHECK(order.ascending[size_t(a)] == (cam.d[size_t(a)] >= 0));
    CHECK(order.at(0, 0, 7) == (order.ascending[0] ? 0u : 6u));
}

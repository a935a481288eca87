// SPDX-License-Identifier: BSD-3-Clause
// The perspective camera (render/camera/perspective.h): its conventions, its refusals, the error
// bounds of a box's tangent map and of a cell's shape about its exact marker against the exact
// projection, and its visibility order against ray/box intersections from the eye.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <random>
#include <vector>

#include "render/camera/perspective.h"
#include "runtime/isoplane.h"
#include "tests/render/camera/ray_box_entry.h"

using namespace isoplane;
using isoplane_test::rayEntry;

namespace {

using Vec3 = std::array<double, 3>;

ViewSpec perspectiveSpec(Vec3 eye, Vec3 look_at, double fov = 40) {
    ViewSpec spec;
    spec.perspective = true;
    spec.eye = eye;
    spec.look_at = look_at;
    spec.fov_deg = fov;
    return spec;
}

}  // namespace

TEST_CASE("perspective camera: image axes, default size and near plane, rays through pixels") {
    const PerspectiveCamera cam = makePerspectiveCamera(perspectiveSpec({100, 10, 5}, {10, 10, 5}), {64, 64, 64}, {1, 1, 2});
    CHECK(cam.width == 512);
    CHECK(cam.height == 512);
    CHECK(cam.d[0] == Approx(-1));
    // u = d x up (+z), v = d x u.
    CHECK(cam.u[1] == Approx(1));
    CHECK(cam.v[2] == Approx(-1));  // rows grow down the screen
    CHECK(cam.near == Approx(1e-3 * std::sqrt(63.0 * 63 + 63 * 63 + 126 * 126)));
    CHECK(cam.s == Approx(2 * std::tan(20 * 3.14159265358979 / 180) / 512));
    // A point on the ray through (x, y) projects back to (x, y).
    for (double x : {0.0, 17.25, 256.0, 511.5})
        for (double y : {3.5, 300.0}) {
            const Vec3 r = rayDirection(cam, x, y);
            const Vec3 p{cam.eye[0] + 37 * r[0], cam.eye[1] + 37 * r[1], cam.eye[2] + 37 * r[2]};
            const ImagePoint ip = projectPoint(cam, p);
            CHECK(ip.x == Approx(x).margin(1e-9));
            CHECK(ip.y == Approx(y).margin(1e-9));
            CHECK(ip.depth > 0);
        }
    // Looking straight down: up falls back to +y.
    const PerspectiveCamera down = makePerspectiveCamera(perspectiveSpec({5, 5, 50}, {5, 5, 0}), {8, 8, 8}, {1, 1, 1});
    CHECK(std::fabs(down.u[0]) + std::fabs(down.u[1]) == Approx(1));
}

TEST_CASE("perspective camera refuses what it cannot set up") {
    const std::array<size_t, 3> dims{8, 8, 8};
    const Vec3 sp{1, 1, 1};
    CHECK_THROWS_WITH(makePerspectiveCamera(perspectiveSpec({1, 2, 3}, {1, 2, 3}), dims, sp), Catch::Contains("must differ"));
    for (double fov : {0.0, -5.0, 170.0, 200.0, double(NAN)})
        CHECK_THROWS_WITH(makePerspectiveCamera(perspectiveSpec({0, 0, 0}, {1, 0, 0}, fov), dims, sp),
                          Catch::Contains("field of view"));
    ViewSpec spec = perspectiveSpec({0, 0, 0}, {1, 0, 0});
    spec.near = -1;
    CHECK_THROWS_WITH(makePerspectiveCamera(spec, dims, sp), Catch::Contains("near"));
    spec = perspectiveSpec({0, 0, double(INFINITY)}, {1, 0, 0});
    CHECK_THROWS_WITH(makePerspectiveCamera(spec, dims, sp), Catch::Contains("finite"));
    spec = perspectiveSpec({0, 0, 0}, {1, 0, 0});
    spec.width = 10;
    CHECK_THROWS_WITH(makePerspectiveCamera(spec, dims, sp), Catch::Contains("width and a height"));
}

TEST_CASE("a box's tangent map stays within its error bound of the exact projection") {
    std::mt19937 rng(7);
    std::uniform_real_distribution<double> unit(0, 1);
    int checked = 0;
    double worst_ratio = 0;
    for (int trial = 0; trial < 200; ++trial) {
        const Vec3 eye{unit(rng) * 100 - 50, unit(rng) * 100 - 50, unit(rng) * 100 - 50};
        const Vec3 look{unit(rng) * 10, unit(rng) * 10, unit(rng) * 10};
        const PerspectiveCamera cam = makePerspectiveCamera(perspectiveSpec(eye, look, 10 + 100 * unit(rng)), {8, 8, 8}, {1, 1, 1});
        const double size = 0.5 + 8 * unit(rng);
        const Vec3 lo{unit(rng) * 20 - 10, unit(rng) * 20 - 10, unit(rng) * 20 - 10};
        const Vec3 hi{lo[0] + size, lo[1] + size * 0.5, lo[2] + size * 2};
        const AffineView m = blockAffine(cam, lo, hi, Vec3{1, 1, 1});
        if (!(m.marker_px < HUGE_VAL)) continue;
        ++checked;
        double worst = 0;
        for (int k = 0; k < 64; ++k) {
            const Vec3 p{lo[0] + unit(rng) * (hi[0] - lo[0]), lo[1] + unit(rng) * (hi[1] - lo[1]), lo[2] + unit(rng) * (hi[2] - lo[2])};
            const ImagePoint ip = projectPoint(cam, p);
            REQUIRE(ip.depth > 0);
            const double ax = m.at_origin[0] + m.J[0][0] * p[0] + m.J[0][1] * p[1] + m.J[0][2] * p[2];
            const double ay = m.at_origin[1] + m.J[1][0] * p[0] + m.J[1][1] * p[1] + m.J[1][2] * p[2];
            worst = std::max({worst, std::fabs(ax - ip.x), std::fabs(ay - ip.y)});
        }
        CHECK(worst <= m.marker_px * (1 + 1e-9) + 1e-9);
        worst_ratio = std::max(worst_ratio, worst / m.marker_px);
        // The map's null direction is the box's view direction.
        const double along = m.J[0][0] * m.dir[0] + m.J[0][1] * m.dir[1] + m.J[0][2] * m.dir[2];
        CHECK(std::fabs(along) < 1e-9 * (1 + std::fabs(m.J[0][0]) + std::fabs(m.J[0][1]) + std::fabs(m.J[0][2])));
    }
    CHECK(checked > 100);
    CHECK(worst_ratio > 0.05);  // the bound is not vacuous
}

TEST_CASE("split order visits every box before the boxes behind it on a ray from the eye") {
    std::mt19937 rng(11);
    std::uniform_real_distribution<double> unit(0, 1);
    const std::array<size_t, 3> n{5, 4, 6};
    const Vec3 sp{1, 1.5, 0.75};
    const size_t box = 2;
    for (int trial = 0; trial < 60; ++trial) {
        // Eyes inside the grid, beside it and far from it.
        const double reach = trial < 20 ? 1.0 : trial < 40 ? 2.0 : 6.0;
        Vec3 eye;
        for (int a = 0; a < 3; ++a) eye[a] = (unit(rng) * reach * 2 - (reach - 1)) * double(n[a] * box) * sp[a] * 0.5;
        const PerspectiveCamera cam = makePerspectiveCamera(perspectiveSpec(eye, {1, 1, 1}), {11, 9, 13}, sp);
        const SplitOrder order = splitOrder(cam, sp, {0, 0, 0}, box);
        std::vector<size_t> rank(n[0] * n[1] * n[2]);
        size_t k = 0;
        for (size_t kz = 0; kz < n[2]; ++kz)
            for (size_t ky = 0; ky < n[1]; ++ky)
                for (size_t kx = 0; kx < n[0]; ++kx)
                    rank[order.at(0, kx, n[0]) + n[0] * (order.at(1, ky, n[1]) + n[1] * order.at(2, kz, n[2]))] = k++;
        for (int ray = 0; ray < 200; ++ray) {
            Vec3 dir{unit(rng) - 0.5, unit(rng) - 0.5, unit(rng) - 0.5};
            std::vector<std::pair<double, size_t>> hits;
            for (size_t z = 0; z < n[2]; ++z)
                for (size_t y = 0; y < n[1]; ++y)
                    for (size_t x = 0; x < n[0]; ++x) {
                        const Vec3 lo{double(x * box) * sp[0], double(y * box) * sp[1], double(z * box) * sp[2]};
                        const Vec3 hi{lo[0] + box * sp[0], lo[1] + box * sp[1], lo[2] + box * sp[2]};
                        const double t = rayEntry(eye, dir, lo, hi);
                        if (t >= 0) hits.push_back({t, rank[x + n[0] * (y + n[1] * z)]});
                    }
            std::sort(hits.begin(), hits.end());
            for (size_t h = 1; h < hits.size(); ++h)
                if (hits[h].first > hits[h - 1].first + 1e-9) CHECK(hits[h - 1].second < hits[h].second);
        }
    }
}

TEST_CASE("boxReach gives blockAffine's bound and depths, to the bit") {
    std::mt19937 rng(11);
    std::uniform_real_distribution<double> unit(0, 1);
    int drawn = 0;
    for (int trial = 0; trial < 300; ++trial) {
        const Vec3 eye{unit(rng) * 100 - 50, unit(rng) * 100 - 50, unit(rng) * 100 - 50};
        const PerspectiveCamera cam = makePerspectiveCamera(perspectiveSpec(eye, {5, 6, 7}, 20 + 80 * unit(rng)), {8, 8, 8}, {1, 1, 1});
        const Vec3 spacing{0.5 + unit(rng), 0.5 + unit(rng), 0.5 + unit(rng)};
        const std::array<size_t, 3> first{size_t(unit(rng) * 30), size_t(unit(rng) * 30), size_t(unit(rng) * 30)};
        const size_t size = size_t(1) << int(unit(rng) * 4);
        const std::array<size_t, 3> count{size, size, size};
        Vec3 lo, hi;
        for (int a = 0; a < 3; ++a) {
            lo[a] = double(first[a]) * spacing[a];
            hi[a] = double(first[a] + count[a]) * spacing[a];
        }
        const AffineView m = blockAffine(cam, lo, hi, spacing);
        const BoxReach reach = boxReach(cam, lo, hi, spacing);
        CHECK(reach.error_px == m.error_px);
        // The depths of the eight corners, one by one.
        double min_depth = HUGE_VAL, max_depth = -HUGE_VAL;
        for (int i = 0; i < 8; ++i) {
            const Vec3 p{(i & 1) ? hi[0] : lo[0], (i & 2) ? hi[1] : lo[1], (i & 4) ? hi[2] : lo[2]};
            const double depth = (p[0] * cam.d[0] + p[1] * cam.d[1] + p[2] * cam.d[2]) -
                                 (cam.eye[0] * cam.d[0] + cam.eye[1] * cam.d[1] + cam.eye[2] * cam.d[2]);
            min_depth = std::min(min_depth, depth), max_depth = std::max(max_depth, depth);
        }
        CHECK(reach.min_depth == min_depth);
        CHECK(reach.max_depth == max_depth);
        CHECK(m.min_depth == min_depth);
        CHECK(m.max_depth == max_depth);
        // The plan's map of a box, given its reach, is the map computed without it.
        const BoxMap box = boxMap(cam, spacing, first, count, 0.0625, &reach);
        const BoxMap plain = boxMap(cam, spacing, first, count, 0.0625);
        CHECK(box.projection.K == plain.projection.K);
        CHECK(box.projection.marker0 == plain.projection.marker0);
        CHECK(box.projection.step == plain.projection.step);
        CHECK(box.dilation == plain.dilation);
        CHECK(box.markers.offset == plain.markers.offset);
        drawn += box.projection.K > 0;
    }
    CHECK(drawn > 50);
}

namespace {

// The image position at which a cell drawn with box map m places world point p of cell `cell`:
// the cell's exact marker (rowMarkerAt) plus p's offset from the linear marker under the map.
std::array<double, 2> drawnPosition(const BoxMap& m, const std::array<size_t, 3>& cell, const Vec3& p) {
    double mu, mv;
    rowMarkerAt(m.markers, markerRow(m.markers, cell[0], cell[1], cell[2]), 0, mu, mv);
    std::array<double, 2> at{mu, mv};
    for (int c = 0; c < 2; ++c) {
        double linear = m.affine.at_origin[size_t(c)] + m.affine.J[size_t(c)][0] * p[0] + m.affine.J[size_t(c)][1] * p[1] +
                        m.affine.J[size_t(c)][2] * p[2];
        double marker = m.projection.marker0[size_t(c)];
        for (int a = 0; a < 3; ++a) marker += double(cell[size_t(a)]) * m.projection.step[size_t(a)][size_t(c)];
        at[size_t(c)] += linear - marker;
    }
    return at;
}

}  // namespace

TEST_CASE("a cell drawn at its exact marker with its box's linear shape stays within the shape bound") {
    std::mt19937 rng(23);
    std::uniform_real_distribution<double> unit(0, 1);
    int checked = 0;
    double worst_ratio = 0;
    for (int trial = 0; trial < 300; ++trial) {
        const Vec3 eye{unit(rng) * 100 - 50, unit(rng) * 100 - 50, unit(rng) * 100 - 50};
        const PerspectiveCamera cam =
            makePerspectiveCamera(perspectiveSpec(eye, {unit(rng) * 10, 5, 7}, 20 + 80 * unit(rng)), {8, 8, 8}, {1, 1, 1});
        const Vec3 spacing{0.5 + unit(rng), 0.5 + unit(rng), 0.5 + unit(rng)};
        const std::array<size_t, 3> first{size_t(unit(rng) * 30), size_t(unit(rng) * 30), size_t(unit(rng) * 30)};
        const size_t size = size_t(1) << int(unit(rng) * 4);
        const BoxMap m = boxMap(cam, spacing, first, {size, size, size}, 0.0625);
        if (!(m.affine.error_px < HUGE_VAL) || m.affine.min_depth <= 0) continue;
        ++checked;
        double worst = 0, worst_marker = 0;
        for (int k = 0; k < 32; ++k) {
            const std::array<size_t, 3> cell{first[0] + size_t(unit(rng) * double(size)), first[1] + size_t(unit(rng) * double(size)),
                                             first[2] + size_t(unit(rng) * double(size))};
            const Vec3 p{(double(cell[0]) + unit(rng)) * spacing[0], (double(cell[1]) + unit(rng)) * spacing[1],
                         (double(cell[2]) + unit(rng)) * spacing[2]};
            const ImagePoint ip = projectPoint(cam, p);
            const std::array<double, 2> at = drawnPosition(m, cell, p);
            worst = std::max({worst, std::fabs(at[0] - ip.x), std::fabs(at[1] - ip.y)});
            // The marker is the exact projection of the cell's centre: drawn there, the centre
            // lands on its true position.
            const Vec3 centre{(double(cell[0]) + 0.5) * spacing[0], (double(cell[1]) + 0.5) * spacing[1],
                              (double(cell[2]) + 0.5) * spacing[2]};
            const ImagePoint ic = projectPoint(cam, centre);
            const std::array<double, 2> lin = drawnPosition(m, cell, centre);
            worst_marker = std::max({worst_marker, std::fabs(lin[0] - ic.x), std::fabs(lin[1] - ic.y)});
        }
        CHECK(worst <= m.affine.error_px * (1 + 1e-9) + 1e-9);
        CHECK(worst_marker <= 1e-9 * (1 + std::fabs(m.markers.offset[0]) + std::fabs(m.markers.offset[1])));
        worst_ratio = std::max(worst_ratio, worst / m.affine.error_px);
    }
    CHECK(checked > 100);
    CHECK(worst_ratio > 0.1);  // the bound is not vacuous
}

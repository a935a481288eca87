// SPDX-License-Identifier: BSD-3-Clause
// The reference's rays (render/reference/scene_rays.h) against the conventions worked out by hand:
// the perspective ray through an image point, t as the depth, the near plane, and the kept
// interval of clip planes and the crop box with the face it is entered by.
#include <catch2/catch.hpp>

#include <cmath>

#include "render/reference/scene_rays.h"
#include "runtime/isoplane.h"

using namespace isoplane;

TEST_CASE("the perspective ray leaves the eye through d + s (x - W/2) u + s (y - H/2) v", "[reference][perspective]") {
    ViewSpec view;
    view.perspective = true;
    view.eye = {-30, 8, 10};
    view.look_at = {10, 8, 10};  // d = +x; up +z: u = d x z = -y, v = d x u = -z
    view.width = 200;
    view.height = 100;
    view.fov_deg = 90;  // s = 2 tan(45 deg) / 100 = 0.02
    const std::array<double, 3> spacing{1, 0.5, 2};
    const SceneRays rays(view, {21, 33, 11}, spacing, Cutaway());
    SceneRay r;
    REQUIRE(rays.ray(105, 45, &r));  // 5 pixels right, 5 up: direction (1, -0.1, 0.1)
    const double len = std::sqrt(1 + 0.01 + 0.01);
    CHECK(r.view[0] == Approx(1 / len));
    CHECK(r.view[1] == Approx(-0.1 / len));
    CHECK(r.view[2] == Approx(0.1 / len));
    // t is the depth along d: the world point at parameter t lies t in front of the eye.
    for (int a = 0; a < 3; ++a) CHECK(r.origin[size_t(a)] * spacing[size_t(a)] == Approx(view.eye[size_t(a)]));
    CHECK((r.origin[0] + 40 * r.dir[0]) * spacing[0] - view.eye[0] == Approx(40));
    // The ray enters the box x >= 0 at depth 30.
    CHECK(r.t0 == Approx(30));
    CHECK(r.entry_cut == -1);
}

TEST_CASE("the near plane starts the ray of an eye inside the volume", "[reference][perspective]") {
    ViewSpec view;
    view.perspective = true;
    view.eye = {5, 5, 5};
    view.look_at = {5, 5, 0};
    view.near = 0.75;
    const SceneRays rays(view, {11, 11, 11}, {1, 1, 1}, Cutaway());
    CHECK(rays.width() == 512);
    SceneRay r;
    REQUIRE(rays.ray(256, 256, &r));
    CHECK(r.t0 == 0.75);
    CHECK(r.t1 == Approx(5));
}

TEST_CASE("clip planes and the crop box clip the ray and name the face it enters by", "[reference][cut]") {
    ViewSpec view;
    view.use_direction = true;
    view.direction = {-1, 0, 0};  // rays along -x; u = +y, v = -z
    Cutaway cut;
    cut.planes = {{2, 0, 0, 12}};   // keep x <= 6 (world), i.e. index x <= 3 at spacing 2
    cut.has_crop = true;
    cut.crop = {{{1, 9}, {0, 9}, {0, 9}}};
    const SceneRays rays(view, {10, 10, 10}, {2, 1, 1}, cut);
    SceneRay r;
    REQUIRE(rays.ray(4.5, 4.5, &r));
    // q = origin + t dir with dir = (-1/2, 0, 0): index x = 3 and x = 1 bound the kept interval.
    const double x_in = r.origin[0] + r.t0 * r.dir[0], x_out = r.origin[0] + r.t1 * r.dir[0];
    CHECK(x_in == Approx(3));
    CHECK(x_out == Approx(1));
    REQUIRE(r.entry_cut == 0);
    CHECK(rays.cutNormal(0)[0] == 1.0);
    CHECK_THROWS_WITH(SceneRays(view, {10, 10, 10}, {1, 1, 1}, [] {
                          Cutaway c;
                          c.has_crop = true;
                          c.crop = {{{0, 9}, {0, 9.5}, {0, 9}}};
                          return c;
                      }()),
                      Catch::Contains("crop box's y range"));
}

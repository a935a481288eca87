// SPDX-License-Identifier: BSD-3-Clause
// Plane-cube section areas on hard cases, against closed forms and the brute-force reference.
#include <catch2/catch.hpp>

#include <cmath>
#include <random>

#include "tablegen/plane_clip.h"
#include "tablegen/reference_entry.h"

using namespace isoplane;

TEST_CASE("axis-aligned planes, including the cube's own faces") {
    for (int axis = 0; axis < 3; ++axis) {
        std::array<double, 3> n{0, 0, 0};
        n[axis] = 2.0;
        CHECK(clippedPlaneArea(n, 1.0) == Approx(1.0));  // the mid plane
        CHECK(clippedPlaneArea(n, 0.0) == Approx(1.0));  // face at 0
        CHECK(clippedPlaneArea(n, 2.0) == Approx(1.0));  // face at 1
        CHECK(clippedPlaneArea(n, -1e-12) == 0.0);       // just outside
        CHECK(clippedPlaneArea(n, 2.0 + 1e-12) == 0.0);
        n[axis] = -2.0;
        CHECK(clippedPlaneArea(n, -1.0) == Approx(1.0));
    }
}

TEST_CASE("near-axis normals such as (1, 1e-9, 1e-9) are stable") {
    CHECK(clippedPlaneArea({1, 1e-9, 1e-9}, 0.5) == Approx(1.0).epsilon(1e-12));
    CHECK(clippedPlaneArea({1e-9, -1, 1e-9}, -0.5) == Approx(1.0).epsilon(1e-12));
    CHECK(clippedPlaneArea({1e-300, 1e-300, 1}, 0.25) == Approx(1.0).epsilon(1e-12));
    // Tilted by 1e-9 and placed on a face: half of the face tilts out (area about 1/2 or 1).
    const double a = clippedPlaneArea({1, 1e-9, 0}, 0.0);
    CHECK(a >= 0.0);
    CHECK(a <= 1.0 + 1e-12);
}

TEST_CASE("maximal, tiny and hexagonal sections") {
    CHECK(clippedPlaneArea({1, -1, 0}, 0.0) == Approx(std::sqrt(2.0)));  // the diagonal plane x = y
    CHECK(clippedPlaneArea({0, 1, 1}, 1.0) == Approx(std::sqrt(2.0)));
    // The central hexagon of n = (1, 1, 1): side sqrt(2)/2, area (3 sqrt(3)/2) (1/2) = 3 sqrt(3)/4.
    CHECK(clippedPlaneArea({1, 1, 1}, 1.5) == Approx(3 * std::sqrt(3.0) / 4));
    // A corner cut x + y + z = e: equilateral triangle of side e sqrt 2, area sqrt(3)/2 e^2.
    for (double e : {1e-3, 1e-6, 1e-9}) CHECK(clippedPlaneArea({1, 1, 1}, e) == Approx(std::sqrt(3.0) / 2 * e * e).epsilon(1e-9));
    CHECK(clippedPlaneArea({1, 1, 1}, 0.0) == 0.0);  // touches vertex 0 only
    CHECK(clippedPlaneArea({1, 1, 1}, 3.0) == 0.0);  // touches vertex 7 only
    CHECK(clippedPlaneArea({1, 1, 0}, 0.0) == 0.0);  // touches the edge x = y = 0 only
    CHECK(clippedPlaneArea({0, 0, 0}, 0.0) == 0.0);
}

TEST_CASE("the fast clip agrees with the brute-force polygon on random planes") {
    std::mt19937_64 rng(9);
    std::uniform_real_distribution<double> u(-1, 1);
    double worst = 0;
    for (int k = 0; k < 200000; ++k) {
        std::array<double, 3> n{u(rng), u(rng), u(rng)};
        if (k % 3 == 0) n[k % 2] *= 1e-7;  // near-degenerate components
        const double c = 1.5 * u(rng) + 0.5 * (n[0] + n[1] + n[2]);
        const double fast = clippedPlaneArea(n, c);
        const long double slow = referencePlaneArea({n[0], n[1], n[2]}, c);
        worst = std::max(worst, double(std::fabs(fast - slow)));
        REQUIRE(std::isfinite(fast));
        REQUIRE(fast <= std::sqrt(2.0) + 1e-12);
    }
    CHECK(worst < 1e-12);
}

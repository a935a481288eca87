// SPDX-License-Identifier: BSD-3-Clause
// The ray-cell cubic (render/reference/trilinear_cell.h) and its first root
// (render/reference/cubic_root.h) on hand-built cells, and against brute-force sampling.
#include <catch2/catch.hpp>

#include <cmath>
#include <random>

#include "render/reference/cubic_root.h"
#include "render/reference/trilinear_cell.h"

using namespace isoplane;
using Vec3 = std::array<double, 3>;

namespace {

// Cell values of a function of the vertex position.
template <class F>
void cellOf(F f, double v[8]) {
    for (int i = 0; i < 8; ++i) v[i] = f(double((i >> 2) & 1), double((i >> 1) & 1), double(i & 1));
}

bool rayRoot(const double v[8], const Vec3& a, const Vec3& b, double level, double* s) {
    double c[4];
    cubicAlongRay(v, a, b, level, c);
    return firstCubicRoot(c, 0.0, 1.0, s);
}

}  // namespace

TEST_CASE("a plane x = 0.3 is hit where the ray crosses it", "[reference][cubic]") {
    double v[8];
    cellOf([](double x, double, double) { return x; }, v);
    double s;
    REQUIRE(rayRoot(v, {0, 0.5, 0.5}, {1, 0, 0}, 0.3, &s));
    CHECK(s == Approx(0.3).margin(1e-14));
    REQUIRE(rayRoot(v, {0, 0.2, 0.1}, {1, 0.5, 0.3}, 0.3, &s));
    CHECK(s == Approx(0.3).margin(1e-14));
    REQUIRE(rayRoot(v, {1, 0.5, 0.5}, {-1, 0, 0}, 0.3, &s));  // from the other side
    CHECK(s == Approx(0.7).margin(1e-14));
    CHECK_FALSE(rayRoot(v, {0.5, 0, 0}, {0, 1, 1}, 0.3, &s));  // parallel to the plane
}

TEST_CASE("a hyperbolic saddle x*y = level", "[reference][cubic]") {
    double v[8];
    cellOf([](double x, double y, double) { return x * y; }, v);  // v[6] = v[7] = 1
    REQUIRE(v[6] == 1.0);
    REQUIRE(v[7] == 1.0);
    double s;
    // Along x at y = 0.5: f = x / 2.
    REQUIRE(rayRoot(v, {0, 0.5, 0.3}, {1, 0, 0}, 0.25, &s));
    CHECK(s == Approx(0.5).margin(1e-14));
    // Along the diagonal x = y = s: f = s^2.
    REQUIRE(rayRoot(v, {0, 0, 0.5}, {1, 1, 0}, 0.25, &s));
    CHECK(s == Approx(0.5).margin(1e-12));
    // Along y at x = 0.2: f <= 0.2 never reaches 0.3: a miss.
    CHECK_FALSE(rayRoot(v, {0.2, 0, 0.5}, {0, 1, 0}, 0.3, &s));
}

TEST_CASE("of two roots along the ray the first is returned", "[reference][cubic]") {
    double v[8];
    cellOf([](double x, double y, double) { return x * y; }, v);
    // x = s, y = 1 - s: f = s - s^2 = 0.2 at s = (1 -+ sqrt(0.2)) / 2.
    double s;
    REQUIRE(rayRoot(v, {0, 1, 0.5}, {1, -1, 0}, 0.2, &s));
    CHECK(s == Approx((1 - std::sqrt(0.2)) / 2).margin(1e-12));
    // Starting past the first root, the second is found.
    double c[4];
    cubicAlongRay(v, {0, 1, 0.5}, {1, -1, 0}, 0.2, c);
    REQUIRE(firstCubicRoot(c, 0.5, 1.0, &s));
    CHECK(s == Approx((1 + std::sqrt(0.2)) / 2).margin(1e-12));
}

TEST_CASE("a tangent (double) root is a hit, a near miss is not", "[reference][cubic]") {
    double v[8];
    cellOf([](double x, double y, double) { return x * y; }, v);
    double s;
    // f = s - s^2 touches 0.25 at s = 0.5 without crossing it.
    REQUIRE(rayRoot(v, {0, 1, 0.5}, {1, -1, 0}, 0.25, &s));
    CHECK(s == Approx(0.5).margin(1e-12));
    CHECK_FALSE(rayRoot(v, {0, 1, 0.5}, {1, -1, 0}, 0.2501, &s));
    // A cubic with a double root inside and a simple root after it: (s - 0.25)^2 (s - 0.75).
    const double c[4] = {-0.25 * 0.25 * 0.75, 0.25 * 0.25 + 2 * 0.25 * 0.75, -(0.5 + 0.75), 1.0};
    REQUIRE(firstCubicRoot(c, 0.0, 1.0, &s));
    CHECK(s == Approx(0.25).margin(1e-9));
}

TEST_CASE("a root at the interval's start or end is found", "[reference][cubic]") {
    const double c[4] = {0.0, 1.0, 0.0, 0.0};  // g = s
    double s;
    REQUIRE(firstCubicRoot(c, 0.0, 1.0, &s));
    CHECK(s == 0.0);
    const double d[4] = {-1.0, 1.0, 0.0, 0.0};  // g = s - 1
    REQUIRE(firstCubicRoot(d, 0.0, 1.0, &s));
    CHECK(s == 1.0);
    const double e[4] = {1.0, 0.0, 0.0, 0.0};  // constant: no root
    CHECK_FALSE(firstCubicRoot(e, 0.0, 1.0, &s));
}

TEST_CASE("the cubic equals the interpolant along the ray, and the gradient its derivative", "[reference][cubic]") {
    std::mt19937 rng(11);
    std::uniform_real_distribution<double> u(-1, 2);
    for (int trial = 0; trial < 50; ++trial) {
        double v[8];
        for (double& x : v) x = u(rng);
        Vec3 a{u(rng), u(rng), u(rng)}, b{u(rng), u(rng), u(rng)};
        double c[4];
        cubicAlongRay(v, a, b, 0.3, c);
        for (double s : {0.0, 0.25, 0.6, 1.0}) {
            Vec3 p{a[0] + s * b[0], a[1] + s * b[1], a[2] + s * b[2]};
            CHECK(evalCubic(c, s) == Approx(trilinearValue(v, p) - 0.3).margin(1e-12));
        }
        Vec3 p{0.3, 0.6, 0.45};
        Vec3 g = trilinearGradient(v, p);
        for (int k = 0; k < 3; ++k) {
            Vec3 hi = p, lo = p;
            hi[size_t(k)] += 1e-6;
            lo[size_t(k)] -= 1e-6;
            CHECK(g[size_t(k)] == Approx((trilinearValue(v, hi) - trilinearValue(v, lo)) / 2e-6).margin(1e-6));
        }
    }
}

TEST_CASE("the first root agrees with brute-force sampling on random cells", "[reference][cubic]") {
    std::mt19937 rng(5);
    std::uniform_real_distribution<double> u(0, 1);
    int hits = 0;
    for (int trial = 0; trial < 400; ++trial) {
        double v[8];
        for (double& x : v) x = u(rng);
        Vec3 a{u(rng), u(rng), 0.0}, b{u(rng) - a[0], u(rng) - a[1], 1.0};  // bottom face to top face
        const double level = 0.5;
        double s;
        bool found = rayRoot(v, a, b, level, &s);
        // Brute force: the first sign change on a fine grid (misses only pairs closer than 1e-5).
        const int steps = 100000;
        double prev = trilinearValue(v, a) - level, brute = -1;
        for (int i = 1; i <= steps && brute < 0; ++i) {
            double t = double(i) / steps;
            double g = trilinearValue(v, {a[0] + t * b[0], a[1] + t * b[1], a[2] + t * b[2]}) - level;
            if (prev == 0) brute = double(i - 1) / steps;
            else if ((g < 0) != (prev < 0) || g == 0) brute = t;
            prev = g;
        }
        if (brute >= 0) {
            REQUIRE(found);
            CHECK(s == Approx(brute).margin(1.01 / steps));
            ++hits;
        } else if (found) {
            // Only a touching pair of roots can hide from the sampling.
            double c[4];
            cubicAlongRay(v, a, b, level, c);
            CHECK(std::fabs(evalCubic(c, s)) < 1e-9);
        }
    }
    CHECK(hits > 100);
}

TEST_CASE("rising_only skips the roots where g falls and the touching ones", "[reference][cubic]") {
    // g = 0.2 - s (1 - s): falls through 0 at (1 - sqrt(0.2)) / 2, rises at (1 + sqrt(0.2)) / 2.
    const double c[4] = {0.2, -1.0, 1.0, 0.0};
    double s;
    REQUIRE(firstCubicRoot(c, 0.0, 1.0, &s));
    CHECK(s == Approx((1 - std::sqrt(0.2)) / 2).margin(1e-12));
    REQUIRE(firstCubicRoot(c, 0.0, 1.0, &s, true));
    CHECK(s == Approx((1 + std::sqrt(0.2)) / 2).margin(1e-12));
    // -(s - 0.5)^2 touches zero from below: a root, but not a rising one.
    const double t[4] = {-0.25, 1.0, -1.0, 0.0};
    CHECK(firstCubicRoot(t, 0.0, 1.0, &s));
    CHECK_FALSE(firstCubicRoot(t, 0.0, 1.0, &s, true));
    // g = s rises from an exact zero at the start.
    const double r[4] = {0.0, 1.0, 0.0, 0.0};
    REQUIRE(firstCubicRoot(r, 0.0, 1.0, &s, true));
    CHECK(s == 0.0);
    const double f[4] = {0.0, -1.0, 0.0, 0.0};  // g = -s falls from it
    CHECK_FALSE(firstCubicRoot(f, 0.0, 1.0, &s, true));
}

TEST_CASE("allCubicRoots lists every root once, the first being firstCubicRoot's", "[reference][cubic]") {
    // g = (s - 0.2)(s - 0.5)(s - 0.8) = s^3 - 1.5 s^2 + 0.66 s - 0.08: in, out, in again.
    const double c[4] = {-0.08, 0.66, -1.5, 1.0};
    double roots[3], first;
    REQUIRE(allCubicRoots(c, 0.0, 1.0, roots) == 3);
    CHECK(roots[0] == Approx(0.2).margin(1e-12));
    CHECK(roots[1] == Approx(0.5).margin(1e-12));
    CHECK(roots[2] == Approx(0.8).margin(1e-12));
    REQUIRE(firstCubicRoot(c, 0.0, 1.0, &first));
    CHECK(first == roots[0]);
    REQUIRE(allCubicRoots(c, 0.0, 1.0, roots, true) == 2);  // the rising ones
    CHECK(roots[0] == Approx(0.2).margin(1e-12));
    CHECK(roots[1] == Approx(0.8).margin(1e-12));
    CHECK(allCubicRoots(c, 0.3, 0.45, roots) == 0);
    // Exact zeros at both ends of g = s^2 - s, each listed once.
    const double ends[4] = {0.0, -1.0, 1.0, 0.0};
    REQUIRE(allCubicRoots(ends, 0.0, 1.0, roots) == 2);
    CHECK(roots[0] == 0.0);
    CHECK(roots[1] == 1.0);
    // A touching extremum -(s - 0.5)^2 is one root, not two, and no rising one.
    const double touch[4] = {-0.25, 1.0, -1.0, 0.0};
    REQUIRE(allCubicRoots(touch, 0.0, 1.0, roots) == 1);
    CHECK(roots[0] == 0.5);
    CHECK(allCubicRoots(touch, 0.0, 1.0, roots, true) == 0);
}

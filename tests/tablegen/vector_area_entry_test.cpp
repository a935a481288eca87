// SPDX-License-Identifier: BSD-3-Clause
// The vector-area method: closed-form face areas, the entry's decisions, and agreement with the
// quadrature reference path.
#include <catch2/catch.hpp>

#include <cmath>
#include <random>

#include "tablegen/reference_entry.h"
#include "tablegen/vector_area_entry.h"

using namespace isoplane;

TEST_CASE("super-level areas of bilinear faces have their closed forms") {
    CHECK(superLevelArea(0, 1, 0, 1, 0.5) == Approx(0.5).margin(1e-15));     // f = u
    CHECK(superLevelArea(0, 0, 1, 1, 0.25) == Approx(0.75).margin(1e-15));   // f = v
    CHECK(superLevelArea(2, 2, 2, 2, 1) == 1);
    CHECK(superLevelArea(0, 0, 0, 0, 1) == 0);
    // f = uv: ∫_{1/4}^1 (1 - 1/(4u)) du = 3/4 - ln(4)/4.
    CHECK(superLevelArea(0, 0, 0, 1, 0.25) == Approx(0.75 - std::log(4.0) / 4).epsilon(1e-14));
    // f = u + v: the triangle above the diagonal's parallel at level 1.5 has area 1/8.
    CHECK(superLevelArea(0, 1, 1, 2, 1.5) == Approx(0.125).epsilon(1e-14));
    // Symmetric in its two face axes and complementary in the level's side.
    std::mt19937 rng(5);
    std::uniform_real_distribution<double> value(0, 9);
    for (int i = 0; i < 2000; ++i) {
        const double a = value(rng), b = value(rng), c = value(rng), d = value(rng), level = value(rng);
        CHECK(superLevelArea(a, b, c, d, level) == Approx(superLevelArea(a, c, b, d, level)).margin(1e-13));
        CHECK(superLevelArea(a, b, c, d, level) + superLevelArea(-a, -b, -c, -d, -level) ==
              Approx(1).margin(1e-13));
    }
}

TEST_CASE("a nearly constant denominator keeps the closed form accurate") {
    // g0 - g1 almost constant across the face: the naive log formula divides by its tiny slope.
    const double area = superLevelArea(1.0, 1.0 + 1e-9, 0.0, 1e-9 + 2e-12, 0.5);
    CHECK(area == Approx(0.5).margin(1e-9));
}

TEST_CASE("linear data gives the clipped plane's vector area exactly") {
    const double x_ramp[8] = {0, 0, 0, 0, 1, 1, 1, 1};  // t = x
    const auto a = trilinearVectorArea(x_ramp, 0.5);
    CHECK(a[0] == Approx(1).margin(1e-15));
    CHECK(a[1] == Approx(0).margin(1e-15));
    CHECK(a[2] == Approx(0).margin(1e-15));
    // t = x + y + z at level 1.5: the regular hexagon of area (3√3/4), normal (1,1,1)/√3.
    double diagonal[8];
    for (int i = 0; i < 8; ++i) diagonal[i] = ((i >> 2) & 1) + ((i >> 1) & 1) + (i & 1);
    const auto h = trilinearVectorArea(diagonal, 1.5);
    for (int k = 0; k < 3; ++k) CHECK(h[k] == Approx(0.75).epsilon(1e-14));
}

TEST_CASE("vector-area entries: empty, ambiguous and never a hole") {
    const uint8_t below[8] = {0, 0, 0, 0, 0, 0, 0, 0};
    CHECK(computeEntry(below, 8, 3.5, Method::VectorArea).flags == kFlagEmpty);
    // Two opposite corner caps of equal size: their vector areas cancel.
    const uint8_t caps[8] = {7, 0, 0, 0, 0, 0, 0, 7};
    const EntryValue c = computeEntry(caps, 8, 3.5, Method::VectorArea);
    CHECK(c.flags == kFlagAmbiguous);
    CHECK(c.plane.area == 0);
    for (int r = 2; r <= 6; ++r) {
        const double level = (r - 1) / 2.0;
        uint8_t v[8];
        uint64_t n = 1;
        for (int i = 0; i < 8; ++i) n *= r;
        for (uint64_t code = 0; code < n; ++code) {
            uint64_t x = code;
            for (int i = 0; i < 8; ++i, x /= r) v[i] = uint8_t(x % r);
            const EntryValue e = computeEntry(v, r, level, Method::VectorArea);
            REQUIRE((e.flags & kFlagHole) == 0);
            if (e.flags) continue;
            REQUIRE(e.plane.area > 0);
            REQUIRE(e.plane.area <= std::sqrt(3.0) * 1.5);
        }
    }
}

TEST_CASE("the closed form agrees with the quadrature reference within float32 rounding") {
    std::mt19937 rng(11);
    for (int r : {3, 8, 10}) {
        const double level = (r - 1) / 2.0;
        double max_area = 0, max_angle = 0;
        for (int k = 0; k < 20000; ++k) {
            uint8_t v[8];
            for (auto& x : v) x = uint8_t(rng() % r);
            const EntryValue e = computeEntry(v, r, level, Method::VectorArea);
            const ReferenceEntry ref = referenceEntry(v, r, level, Method::VectorArea);
            REQUIRE(e.flags == ref.flags);
            if (e.flags) continue;
            max_area = std::max(max_area, double(std::fabs(e.plane.area - ref.area)));
            const long double* b = ref.normal.data();
            const float* a = e.plane.normal;
            const long double cross[3] = {a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]};
            const long double dot = a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
            const long double sine = std::sqrt(cross[0] * cross[0] + cross[1] * cross[1] + cross[2] * cross[2]);
            max_angle = std::max(max_angle, double(std::atan2(sine, dot)));
        }
        INFO("r = " << r);
        CHECK(max_area < 1e-6);   // the float32 entry against long double
        CHECK(max_angle < 1e-6);
    }
}

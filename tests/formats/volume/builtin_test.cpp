// SPDX-License-Identifier: BSD-3-Clause
// The built-in sphere (paper section 5.1, Figure 5) and Marschner-Lobb volumes against their
// defining formulas.
#include "formats/volume/builtin.h"

#include <catch2/catch.hpp>

#include <cmath>
#include <vector>

using namespace isoplane;

namespace {

// The sphere's definition written out independently of builtin.cpp.
uint8_t sphereByFormula(size_t x, size_t y, size_t z, size_t n) {
    const double c = (double(n) - 1) / 2;
    const double d = std::sqrt((x - c) * (x - c) + (y - c) * (y - c) + (z - c) * (z - c));
    const double v = std::round(127.5 - (d - 0.47 * double(n)) * 255.0 / 8.0);
    return uint8_t(v < 0 ? 0 : v > 255 ? 255 : v);
}

}  // namespace

TEST_CASE("the sphere volume equals its formula at every sample (fast fill is exact)") {
    for (size_t n : {2, 3, 17, 64, 101}) {
        INFO("n = " << n);
        const Volume v = makeSphereVolume(n);
        REQUIRE(v.dims == std::array<size_t, 3>{n, n, n});
        REQUIRE(v.type == ScalarType::UInt8);
        const uint8_t* s = v.as<uint8_t>();
        size_t mismatches = 0;
        for (size_t z = 0; z < n; ++z)
            for (size_t y = 0; y < n; ++y)
                for (size_t x = 0; x < n; ++x)
                    mismatches += s[x + n * (y + n * z)] != sphereByFormula(x, y, z, n);
        CHECK(mismatches == 0);
    }
}

TEST_CASE("the 256^3 sphere: bright centre, dark corner, level 127.5 at radius 0.47 n") {
    const size_t n = 256;
    const Volume v = makeSphereVolume(n);
    CHECK(v.source == "builtin:sphere:256");
    CHECK_FALSE(v.mapped);
    CHECK(v.owner);
    CHECK(v.value(128, 128, 128) == 255);
    CHECK(v.value(127, 127, 127) == 255);
    CHECK(v.value(0, 0, 0) == 0);
    CHECK(v.value(255, 255, 255) == 0);
    CHECK(v.value(255, 0, 127) == 0);
    // Walk out from the centre along +x and interpolate where the samples cross the level; the
    // samples are rounded, which moves the crossing by at most 0.5 / (255/8) = 0.016 voxels.
    const double c = 127.5;
    double crossing = -1;
    for (size_t x = 128; x + 1 < n; ++x) {
        // The centre line y = z = 127.5 falls between samples; average the four around it.
        auto line = [&](size_t xx) {
            return (v.value(xx, 127, 127) + v.value(xx, 128, 127) + v.value(xx, 127, 128) +
                    v.value(xx, 128, 128)) / 4;
        };
        const double a = line(x), b = line(x + 1);
        if (a > kSphereLevel && b <= kSphereLevel) {
            crossing = double(x) + (a - kSphereLevel) / (a - b);
            break;
        }
    }
    // Off-axis by sqrt(0.5) voxel: the crossing lies at sqrt(R^2 - 0.5) from the centre.
    const double radius = sphereRadius(n);
    CHECK(radius == Approx(120.32));
    CHECK(crossing - c == Approx(std::sqrt(radius * radius - 0.5)).margin(0.05));
    // The continuous field is exactly the level on the sphere and decreases outward.
    CHECK(sphereField({c + radius, c, c}, n) == Approx(kSphereLevel));
    CHECK(sphereField({c + radius + 1, c, c}, n) == Approx(kSphereLevel - 255.0 / 8));
    const std::array<double, 3> g = sphereGradient({c + 10, c, c}, n);
    CHECK(g[0] == Approx(-255.0 / 8));
    CHECK(g[1] == 0);
}

TEST_CASE("Marschner-Lobb spot values and gradient against the formula") {
    const double pi = 3.14159265358979323846;
    auto formula = [&](double x, double y, double z) {
        const double r = std::sqrt(x * x + y * y);
        const double rho = std::cos(2 * pi * 6 * std::cos(pi * r / 2));
        return (1 - std::sin(pi * z / 2) + 0.25 * (1 + rho)) / 2.5;
    };
    // At the origin rho = cos(12 pi) = 1: f = (1 + 0.5) / 2.5.
    CHECK(marschnerLobb(0, 0, 0) == Approx(0.6));
    // At z = 1, r = 1: rho = cos(0) = 1, f = (0 + 0.5) / 2.5.
    CHECK(marschnerLobb(1, 0, 1) == Approx(0.2));
    for (const auto& p : {std::array<double, 3>{0.3, -0.2, 0.1}, {-0.9, 0.4, -0.7}, {0.05, 0.0, 0.99}}) {
        CHECK(marschnerLobb(p[0], p[1], p[2]) == Approx(formula(p[0], p[1], p[2])).epsilon(1e-12));
        // Central differences of the formula, h = 1e-6.
        const double h = 1e-6;
        const std::array<double, 3> g = marschnerLobbGradient(p[0], p[1], p[2]);
        CHECK(g[0] == Approx((formula(p[0] + h, p[1], p[2]) - formula(p[0] - h, p[1], p[2])) / (2 * h)).epsilon(1e-5));
        CHECK(g[1] == Approx((formula(p[0], p[1] + h, p[2]) - formula(p[0], p[1] - h, p[2])) / (2 * h)).epsilon(1e-5));
        CHECK(g[2] == Approx((formula(p[0], p[1], p[2] + h) - formula(p[0], p[1], p[2] - h)) / (2 * h)).epsilon(1e-5));
    }
    const std::array<double, 3> g0 = marschnerLobbGradient(0, 0, 0);
    CHECK(g0[0] == 0);
    CHECK(g0[1] == 0);
}

TEST_CASE("the Marschner-Lobb volume samples the function on [-1, 1]^3") {
    const size_t n = 41;
    const Volume v = makeMarschnerLobbVolume(n);
    REQUIRE(v.dims == std::array<size_t, 3>{n, n, n});
    CHECK(v.type == ScalarType::Float32);
    CHECK(v.spacing == std::array<double, 3>{1, 1, 1});
    CHECK(v.source == "builtin:marschner-lobb:41");
    auto at = [&](size_t i) { return -1 + 2.0 * double(i) / double(n - 1); };
    size_t mismatches = 0;
    for (size_t z = 0; z < n; ++z)
        for (size_t y = 0; y < n; ++y)
            for (size_t x = 0; x < n; ++x)
                mismatches += v.value(x, y, z) != double(float(marschnerLobb(at(x), at(y), at(z))));
    CHECK(mismatches == 0);
    CHECK(v.value(20, 20, 20) == Approx(0.6));  // the centre sample is the origin
}

TEST_CASE("loadVolumeOrBuiltin builds the named volumes") {
    const Volume s = loadVolumeOrBuiltin("builtin:sphere:32");
    CHECK(s.dims == std::array<size_t, 3>{32, 32, 32});
    CHECK(s.value(16, 16, 16) == 255);
    const Volume m = loadVolumeOrBuiltin("builtin:marschner-lobb");
    CHECK(m.dims == std::array<size_t, 3>{64, 64, 64});
    CHECK(m.type == ScalarType::Float32);
}

TEST_CASE("a built-in of size 0 is refused, not read as the default size") {
    for (const char* spec : {"builtin:sphere:0", "builtin:marschner-lobb:0", "builtin:sphere:00"}) {
        INFO(spec);
        REQUIRE_THROWS_WITH(loadVolumeOrBuiltin(spec), Catch::Contains(spec) && Catch::Contains("at least 2"));
    }
}

TEST_CASE("sampleRange leaves NaN samples out and reports a volume that holds only NaN") {
    std::vector<float> samples(27, std::nanf(""));
    Volume v;
    v.dims = {3, 3, 3};
    v.type = ScalarType::Float32;
    v.data = samples.data();
    double lo = -7, hi = -7;
    CHECK_FALSE(sampleRange(v, &lo, &hi));
    CHECK(lo == -7);
    samples[4] = 2.5f, samples[20] = -1.0f;
    REQUIRE(sampleRange(v, &lo, &hi));
    CHECK(lo == -1.0);
    CHECK(hi == 2.5);
    const Volume s = loadVolumeOrBuiltin("builtin:sphere:16");
    REQUIRE(sampleRange(s, &lo, &hi));
    CHECK(lo == 0);
    CHECK(hi == 255);
}

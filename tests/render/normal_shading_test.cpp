// SPDX-License-Identifier: BSD-3-Clause
// NormalShading (render/normal_shading.h), bit for bit against color() of three floats: a normal
// given in a vector's lanes, for the headlight table and other lights; and the headlight colours
// of four normals at once, unit and unnormalized, tiny and huge, facing away, at the bins' ends,
// in every lane and with lanes left out.
#include <catch2/catch.hpp>

#include <array>
#include <cmath>
#include <cstdint>
#include <random>
#include <vector>

#include "render/normal_shading.h"

using namespace isoplane;

namespace {

// Normals of every direction and scale, with exact zeros, negative zeros and axis directions.
std::vector<std::array<float, 3>> someNormals(int n) {
    std::mt19937 rng(3);
    std::normal_distribution<float> gauss(0, 1);
    std::uniform_int_distribution<int> scale(-20, 20);
    std::vector<std::array<float, 3>> out;
    for (int i = 0; i < n; ++i) {
        std::array<float, 3> v{gauss(rng), gauss(rng), gauss(rng)};
        for (float& c : v) c = std::ldexp(c, scale(rng));
        if (i % 7 == 0) v[size_t(i % 3)] = (i % 2) ? 0.0f : -0.0f;
        if (v[0] == 0 && v[1] == 0 && v[2] == 0) v[0] = 1;
        out.push_back(v);
    }
    out.push_back({1, 0, 0}), out.push_back({0, -1, 0}), out.push_back({-0.0f, 0, 1});
    return out;
}

void requireSameColors(NormalShading& shading) {
    int checked = 0;
    for (const std::array<float, 3>& v : someNormals(200000)) {
        const uint32_t scalar = shading.color(v[0], v[1], v[2]);
        const uint32_t lanes = shading.color(simd::f32x4(v[0], v[1], v[2], std::nanf("")));
        if (scalar != lanes) {
            INFO("normal " << v[0] << ", " << v[1] << ", " << v[2]);
            REQUIRE(scalar == lanes);
        }
        ++checked;
    }
    CHECK(checked == 200003);
}

}  // namespace

TEST_CASE("a normal's colour from a vector's lanes: the headlight table's bits") {
    NormalShading shading;
    const Lighting headlight;
    for (const std::array<double, 3> d : {std::array<double, 3>{0, 0, 1}, std::array<double, 3>{0.48, -0.6, 0.64},
                                          std::array<double, 3>{-0.267261, 0.534522, -0.801784}}) {
        shading.prepare(headlight, d);
        requireSameColors(shading);
    }
    // The colours are not all one: the table was read at many bins.
    shading.prepare(headlight, {0, 0, 1});
    CHECK(shading.color(simd::f32x4(0, 0, -1, 0)) != shading.color(simd::f32x4(1, 0, -1, 0)));
}

TEST_CASE("a normal's colour from a vector's lanes: the octahedral table's bits under a fixed light") {
    NormalShading shading;
    Lighting fixed;
    fixed.lights.assign(1, DirectionalLight{});
    fixed.lights[0].to_light = {0.6, 0, 0.8};
    shading.prepare(fixed, {0, 0, 1});
    requireSameColors(shading);
}

TEST_CASE("headlightColors4 gives color()'s colour in every lane it is asked for", "[shading]") {
    NormalShading shading;
    const std::array<double, 3> views[] = {{0, 0, 1}, {0.6, -0.48, 0.64}, {-0.267261, 0.534522, -0.801784}};
    std::mt19937 rng(7);
    std::uniform_real_distribution<float> unit(-1.0f, 1.0f);
    std::uniform_int_distribution<int> exponent(-30, 30);
    for (const auto& d : views) {
        shading.prepare(Lighting(), d);
        REQUIRE(shading.headlightOnly());
        std::vector<std::array<float, 3>> normals = {{float(-d[0]), float(-d[1]), float(-d[2])},
                                                      {float(d[0]), float(d[1]), float(d[2])},
                                                      {1e-20f, 0, 0}, {0, 3e18f, -3e18f}, {0, 0, 1}};
        for (int k = 0; k < 400; ++k) {
            const float scale = std::ldexp(1.0f, exponent(rng));
            normals.push_back({unit(rng) * scale, unit(rng) * scale, unit(rng) * scale});
        }
        size_t checked = 0;
        for (size_t i = 0; i + 4 <= normals.size(); ++i) {
            float x[4], y[4], z[4];
            for (int l = 0; l < 4; ++l) x[l] = normals[i + l][0], y[l] = normals[i + l][1], z[l] = normals[i + l][2];
            const int lanes = int(i % 15) + 1;  // every non-empty set of lanes
            uint32_t got[4] = {0xdeadbeef, 0xdeadbeef, 0xdeadbeef, 0xdeadbeef};
            shading.headlightColors4(simd::f32x4::load(x), simd::f32x4::load(y), simd::f32x4::load(z), lanes, got);
            for (int l = 0; l < 4; ++l) {
                INFO("normal " << x[l] << " " << y[l] << " " << z[l] << ", lane " << l);
                if (lanes >> l & 1) {
                    CHECK(got[l] == shading.color(x[l], y[l], z[l]));
                    ++checked;
                } else {
                    CHECK(got[l] == 0xdeadbeef);
                }
            }
        }
        CHECK(checked > 700);
    }
}

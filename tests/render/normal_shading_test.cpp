// SPDX-License-Identifier: BSD-3-Clause
// NormalShading (render/normal_shading.h): a normal given in a vector's lanes takes the colour of
// the same normal given as three floats, bit for bit, for the headlight table and other lights.
#include <catch2/catch.hpp>

#include <array>
#include <cmath>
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

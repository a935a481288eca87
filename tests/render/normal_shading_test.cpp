// SPDX-License-Identifier: BSD-3-Clause
// The headlight colours of render/normal_shading.h four normals at once against color() one at a
// time, bit for bit: unit and unnormalized normals, tiny and huge ones, normals facing away, the
// bins' ends, in every lane and with lanes left out.
#include <catch2/catch.hpp>

#include <array>
#include <cmath>
#include <cstdint>
#include <random>
#include <vector>

#include "render/normal_shading.h"

using namespace isoplane;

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

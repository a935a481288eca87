// SPDX-License-Identifier: BSD-3-Clause
// The 'add' operator (render/composite.h, paper section 4.4) against hand-computed pixels.
#include <catch2/catch.hpp>

#include <cstring>
#include <random>

#include "render/composite.h"

using namespace isoplane;

TEST_CASE("two half-covering fragments of one surface fill the pixel (paper's example)") {
    float px[4] = {0, 0, 0, 0};
    const float red[3] = {1, 0, 0}, blue[3] = {0, 0, 1};
    compositeAdd(px, red, 0.5f);
    CHECK(px[0] == 0.5f);
    CHECK(px[3] == 0.5f);
    compositeAdd(px, blue, 0.5f);
    // 'over' would give alpha 0.75; 'add' gives 1 with both colours at half weight.
    CHECK(px[3] == 1.0f);
    CHECK(px[0] == 0.5f);
    CHECK(px[2] == 0.5f);
}

TEST_CASE("F_B = min((1 - alpha_A) / alpha_B, 1) when the fragment overfills") {
    float px[4] = {0, 0, 0, 0};
    const float grey[3] = {0.5f, 0.5f, 0.5f}, white[3] = {1, 1, 1};
    compositeAdd(px, grey, 0.7f);   // A: alpha 0.7, C = 0.35
    compositeAdd(px, white, 0.5f);  // F_B = 0.3 / 0.5 = 0.6: C += 0.6 * 0.5 = 0.3
    CHECK(px[3] == 1.0f);
    CHECK(px[0] == Approx(0.65f));
    // A finished pixel takes no more light.
    compositeAdd(px, white, 0.9f);
    CHECK(px[0] == Approx(0.65f));
    CHECK(px[3] == 1.0f);
}

TEST_CASE("fragments that fit are added unchanged") {
    float px[4] = {0, 0, 0, 0};
    const float c1[3] = {0.2f, 0.4f, 0.6f}, c2[3] = {1, 0.5f, 0};
    compositeAdd(px, c1, 0.25f);
    compositeAdd(px, c2, 0.5f);
    CHECK(px[3] == Approx(0.75f));
    CHECK(px[0] == Approx(0.25f * 0.2f + 0.5f * 1.0f));
    CHECK(px[1] == Approx(0.25f * 0.4f + 0.5f * 0.5f));
    CHECK(px[2] == Approx(0.25f * 0.6f));
    // Exactly the remaining room: alpha lands on 1 exactly.
    compositeAdd(px, c1, 0.25f);
    CHECK(px[3] == 1.0f);
}

TEST_CASE("compositeAdd4 is compositeAdd bit for bit, and leaves finished pixels and zero fragments alone") {
    std::mt19937 rng(5);
    std::uniform_real_distribution<float> unit(0.0f, 1.0f);
    for (int i = 0; i < 20000; ++i) {
        const float rgb[3] = {unit(rng), unit(rng), unit(rng)};
        float a[4] = {0, 0, 0, 0}, b[4] = {0, 0, 0, 0};
        for (int k = 0; k < 6; ++k) {
            // Mix in exact zeros and full fragments, the cases the branchless form must not change.
            const int pick = int(rng() % 8);
            const float alpha = pick == 0 ? 0.0f : pick == 1 ? 1.0f : unit(rng) * 0.6f;
            compositeAdd(a, rgb, alpha);
            compositeAdd4(b, simd::f32x4(rgb[0], rgb[1], rgb[2], 1.0f), alpha);
            for (int c = 0; c < 4; ++c) REQUIRE(std::memcmp(&a[c], &b[c], sizeof(float)) == 0);
        }
    }
    float px[4] = {0.3f, 0.2f, 0.1f, 1.0f};
    compositeAdd4(px, simd::f32x4(1, 1, 1, 1), 0.5f);
    CHECK(px[0] == 0.3f);
    CHECK(px[3] == 1.0f);
    float open[4] = {0.1f, 0.1f, 0.1f, 0.25f};
    compositeAdd4(open, simd::f32x4(1, 1, 1, 1), 0.0f);
    CHECK(open[0] == 0.1f);
    CHECK(open[3] == 0.25f);
}

// The 'add' operator (render/composite.h, paper section 4.4) against hand-computed pixels.
#include <catch2/catch.hpp>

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

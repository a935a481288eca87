// SPDX-License-Identifier: BSD-3-Clause
// 'add' (render/composite.h) when a fragment exactly fills the room its pixel has left: the pixel
// ends at alpha exactly 1 (kFinishedAlpha, which occlusion culling relies on), compositeAdd4
// reports it finished, and it takes no more light; a fragment just short of the room leaves it open.
#include <catch2/catch.hpp>

#include "render/composite.h"

using namespace isoplane;

TEST_CASE("a fragment that exactly fills the room finishes the pixel", "[composite]") {
    const float rgb[3] = {0.2f, 0.6f, 1.0f};
    const simd::f32x4 rgb1(rgb[0], rgb[1], rgb[2], 1.0f);
    for (float alpha_a : {0.0f, 0.3f, 0.5f, 0.7f, 0.1f, 0.93f}) {
        INFO("alpha_A " << alpha_a);
        const float room = 1.0f - alpha_a;
        float px[4] = {0.1f * alpha_a, 0.2f * alpha_a, 0.3f * alpha_a, alpha_a};
        CHECK(compositeAdd4(px, rgb1, room) == 1);
        CHECK(px[3] == 1.0f);
        float scalar[4] = {0.1f * alpha_a, 0.2f * alpha_a, 0.3f * alpha_a, alpha_a};
        compositeAdd(scalar, rgb, room);
        CHECK(scalar[3] == 1.0f);
        for (int c = 0; c < 4; ++c) CHECK(px[c] == scalar[c]);
        // Finished: nothing more changes it.
        const float before[4] = {px[0], px[1], px[2], px[3]};
        CHECK(compositeAdd4(px, rgb1, 0.5f) == 1);
        for (int c = 0; c < 4; ++c) CHECK(px[c] == before[c]);
        // Just short of the room: still open.
        float open[4] = {0, 0, 0, alpha_a};
        const float short_of_room = room * 0.5f;
        CHECK(compositeAdd4(open, rgb1, short_of_room) == 0);
        CHECK(open[3] < 1.0f);
    }
}

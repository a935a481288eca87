// SPDX-License-Identifier: BSD-3-Clause
// A third compositing operator, written only here: front-to-back 'over' of translucent fragments
// (premultiplied: C += (1 - alpha_A) alpha_B c, alpha += (1 - alpha_A) alpha_B). It is one type
// and one row (overOperatorRow), and the partial-image replay and the tile compositor take it
// through that row alone: what a new operator of the renderer costs beyond its band kernel. Its
// result depends on the order of fragments, so a compositor that replays out of order fails.
#pragma once

#include <cstring>

#include "render/ops/operator.h"

namespace isoplane_test {

struct OverOperator {
    // Not one of CompositeMode's values: the row is used directly, never looked up by mode.
    static constexpr isoplane::CompositeMode kMode = isoplane::CompositeMode(7);
    static constexpr const char* kName = "over";
    static constexpr bool kKeepsMasks = false;
    static constexpr bool kResolves = false;

    static bool finished(const float* px) { return px[3] >= 1.0f; }
    // rgb: straight colour; alpha_b in [0, 1].
    static void composite(float* px, const float rgb[3], float alpha_b) {
        const float t = (1.0f - px[3]) * alpha_b;
        for (int c = 0; c < 3; ++c) px[c] += t * rgb[c];
        px[3] += t;
    }
    // The packed colour's bytes (byte 0 red) over 255, as the renderer's colours.
    static void unpack(uint32_t color, float rgb[3]) {
        for (int c = 0; c < 3; ++c) rgb[c] = float((color >> (8 * c)) & 0xffu) * (1.0f / 255.0f);
    }
    static void replay(const isoplane::PixelEvent& e, float* px, uint16_t*) {
        float rgb[3], b;
        unpack(e.color, rgb);
        std::memcpy(&b, &e.amount, 4);
        composite(px, rgb, b);
    }
    static void noteOwn(const isoplane::PixelEvent&, uint16_t*) {}
    static bool reopens(const float*, uint16_t) { return false; }
    static uint64_t resolve(const uint16_t*, int, int, int, int, float*) { return 0; }
    static bool summary(uint16_t) { return false; }
    static uint16_t expand(bool) { return 0; }
};

inline const isoplane::CompositeOperator& overOperatorRow() {
    static const isoplane::CompositeOperator row = isoplane::operatorRow<OverOperator>();
    return row;
}

}  // namespace isoplane_test

// SPDX-License-Identifier: BSD-3-Clause
// The paper's 'add' operator (section 4.4; render/composite.h) as an operator type
// (render/ops/operator.h). A recorded change holds the fragment's packed colour and its alpha_B.
#pragma once

#include <cstring>

#include "render/composite.h"
#include "render/ops/operator.h"

namespace isoplane {

struct AddOperator {
    static constexpr CompositeMode kMode = CompositeMode::Add;
    static constexpr const char* kName = "add";
    static constexpr bool kKeepsMasks = false;
    static constexpr bool kResolves = false;
    static constexpr bool kDrawsPolygons = false;

    static bool finished(const float* px) { return px[3] >= kFinishedAlpha; }
    // The band kernel's call: compositeAdd4's contract (returns 1 when the pixel is finished after).
    static int composite(float* px, simd::f32x4 rgb1, simd::f32x4 b4) { return compositeAdd4(px, rgb1, b4); }
    static int composite(float* px, simd::f32x4 rgb1, float alpha_b) { return compositeAdd4(px, rgb1, alpha_b); }
    static void replay(const PixelEvent& e, float* px, uint16_t*) {
        float b;
        std::memcpy(&b, &e.amount, 4);
        compositeAdd4(px, unpackColor(e.color), b);
    }
    static void noteOwn(const PixelEvent&, uint16_t*) {}
    static bool reopens(const float*, uint16_t) { return false; }
    static uint64_t resolve(const uint16_t*, int, int, int, int, float*) { return 0; }
    static bool summary(uint16_t) { return false; }
    static uint16_t expand(bool) { return 0; }
};

template <>
struct OperatorOf<CompositeMode::Add> {
    using type = AddOperator;
};

}  // namespace isoplane

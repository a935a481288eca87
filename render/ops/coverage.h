// SPDX-License-Identifier: BSD-3-Clause
// The coverage operator (4 x 4 sub-sample masks united front to back, with the crack-closing
// resolve; render/coverage.h) as an operator type (render/ops/operator.h). A recorded change holds
// the fragment's packed colour and the sub-samples it newly covered.
#pragma once

#include "render/composite.h"
#include "render/coverage.h"
#include "render/ops/operator.h"

namespace isoplane {

struct CoverageOperator {
    static constexpr CompositeMode kMode = CompositeMode::Coverage;
    static constexpr const char* kName = "coverage";
    static constexpr bool kKeepsMasks = true;
    static constexpr bool kResolves = true;
    static constexpr bool kDrawsPolygons = true;

    // A full mask has alpha exactly 1, and only a full mask has: the alpha test is the mask test.
    static bool finished(const float* px) { return px[3] >= kFinishedAlpha; }
    // The band kernel's call: `added` sub-samples, newly covered, take the colour rgb1.
    static void composite(float* px, simd::f32x4 rgb1, uint32_t added, bool full) {
        compositeCoverageShare(px, rgb1, added, full);
    }
    // Sub-samples already taken drop out: the first fragment over a sub-sample keeps it.
    static void replay(const PixelEvent& e, float* px, uint16_t* mask) {
        const uint32_t had = *mask, added = e.amount & ~had & kCoverageFull;
        if (added == 0) return;
        const uint32_t now = had | added;
        *mask = uint16_t(now);
        compositeCoverageShare(px, unpackColor(e.color), added, now == kCoverageFull);
    }
    static void noteOwn(const PixelEvent& e, uint16_t* mask) { *mask = uint16_t(*mask | e.amount); }
    // The resolve makes opaque only pixels whose mask is not full, and every other pixel's alpha is
    // its coverage (popcount / 16, 1 only when full): so alpha 1 under a mask not full is a
    // pixel the resolve closed.
    static bool reopens(const float* px, uint16_t mask) { return mask != kCoverageFull && px[3] == 1.0f; }
    static uint64_t resolve(const uint16_t* masks, int width, int height, int row0, int row1, float* rgba) {
        return closeCoverageCracks(masks, width, height, row0, row1, rgba);
    }
    // The resolve asks of a neighbour only whether it is at least half covered.
    static bool summary(uint16_t mask) { return __builtin_popcount(mask) >= kCloseMinSamples; }
    static uint16_t expand(bool bit) { return bit ? uint16_t(kCoverageFull) : uint16_t(0); }
};

template <>
struct OperatorOf<CompositeMode::Coverage> {
    using type = CoverageOperator;
};

}  // namespace isoplane

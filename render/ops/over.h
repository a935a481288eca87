// SPDX-License-Identifier: BSD-3-Clause
// The 'over' operator: translucent layers of isosurfaces composited front to back in
// premultiplied RGBA (C += (1 - A) a c, A += (1 - A) a) per 4 x 4 sub-sample, as an operator type
// (render/ops/operator.h). The per-sub-sample state (which layer covered which sub-sample) lives in
// the traversal's layer masks (render/cpu/composite_over.h, docs/design/compositing.md): the band
// kernel turns a fragment into one weight per pixel, the sum over the sub-samples it adds of their
// transmittance times the layer's opacity / 16, and this operator adds that weight times the
// colour. A recorded change holds the packed colour and the weight's float bits, its sign bit set
// when the pixel became opaque (every sub-sample behind an opaque layer) and bit 30 when the weight
// is negative (the resolve, render/ops/over_resolve.h, takes back the share of a layer behind a
// closed crack): replaying the changes of one render in order repeats its float operations. Two parts' changes do not combine (a part
// behind does not know the transmittance in front), so the distributed renderer refuses layers.
#pragma once

#include <cstdint>
#include <cstring>

#include "render/composite.h"
#include "render/ops/operator.h"

namespace isoplane {

struct OverOperator {
    static constexpr CompositeMode kMode = CompositeMode::Over;
    static constexpr const char* kName = "over";
    static constexpr bool kKeepsMasks = false;
    static constexpr bool kResolves = false;
    static constexpr bool kDrawsPolygons = true;
    static constexpr uint32_t kOpaqueBit = 0x80000000u;
    // Set for a negative weight. Free in the bits of |weight|: every weight has |weight| <= 1,
    // whose exponent's top bit (bit 30) is clear.
    static constexpr uint32_t kNegativeBit = 0x40000000u;

    // Alpha is set to exactly 1 when, and only when, every sub-sample lies behind an opaque layer.
    static bool finished(const float* px) { return px[3] >= kFinishedAlpha; }
    // The band kernel's call: px += weight * rgb1 (rgb1 = (r, g, b, 1)); alpha exactly 1 when opaque.
    static void composite(float* px, simd::f32x4 rgb1, float weight, bool opaque) {
        const simd::f32x4 sum = simd::f32x4::load(px) + rgb1 * simd::f32x4::splat(weight);
        sum.store(px);
        if (opaque) px[3] = 1.0f;
    }
    // The amount a change records: the bits of |weight| (at most 1), the sign bit for an opaque
    // pixel, kNegativeBit for a negative weight.
    static uint32_t amount(float weight, bool opaque) {
        uint32_t bits;
        std::memcpy(&bits, &weight, 4);
        const uint32_t negative = (bits & 0x80000000u) ? kNegativeBit : 0u;
        return (bits & ~(kOpaqueBit | kNegativeBit)) | negative | (opaque ? kOpaqueBit : 0u);
    }
    static void replay(const PixelEvent& e, float* px, uint16_t*) {
        const uint32_t bits = (e.amount & ~(kOpaqueBit | kNegativeBit)) | ((e.amount & kNegativeBit) ? 0x80000000u : 0u);
        float weight;
        std::memcpy(&weight, &bits, 4);
        composite(px, unpackColor(e.color), weight, (e.amount & kOpaqueBit) != 0);
    }
    static void noteOwn(const PixelEvent&, uint16_t*) {}
    static bool reopens(const float*, uint16_t) { return false; }
    static uint64_t resolve(const uint16_t*, int, int, int, int, float*) { return 0; }
    static bool summary(uint16_t) { return false; }
    static uint16_t expand(bool) { return 0; }
};

template <>
struct OperatorOf<CompositeMode::Over> {
    using type = OverOperator;
};

}  // namespace isoplane

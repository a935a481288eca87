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

// A pixel's mask slots four at a time, as the 16-bit lanes of one word (slot L in bits 16 L to
// 16 L + 15): tests of all four at once, without a branch or a loop over the slots.
namespace mask_lanes {

static_assert(__BYTE_ORDER__ == __ORDER_LITTLE_ENDIAN__, "mask slots are read as the lanes of one word");

inline uint64_t load(const uint16_t* masks) {
    uint64_t lanes;
    std::memcpy(&lanes, masks, sizeof lanes);
    return lanes;
}
// Bit 0 of each lane (bits 0, 16, 32, 48) as bits 0 to 3: the product moves them to bits 48 to
// 51, its other terms landing on distinct bits below 48.
inline uint32_t gather(uint64_t low_bits) {
    return uint32_t((low_bits * ((1ull << 48) | (1ull << 33) | (1ull << 18) | (1ull << 3))) >> 48) & 0xfu;
}
// Bit L set for each lane L of x that is not zero: bit 15 of ((lane & 0x7fff) + 0x7fff) | lane is
// set exactly then, and no lane carries into the next.
inline uint32_t nonzero(uint64_t x) {
    constexpr uint64_t kLow15 = 0x7fff7fff7fff7fffull, kHigh = 0x8000800080008000ull;
    return gather(((((x & kLow15) + kLow15) | x) & kHigh) >> 15);
}
// Bit L set for each lane L of x with at least k set bits (1 <= k <= 16): the lanes' bits counted
// in place (each byte's count, then the lane's in its low 5 bits), and count + 32 - k reaching 32.
inline uint32_t atLeast(uint64_t x, int k) {
    x = x - ((x >> 1) & 0x5555555555555555ull);
    x = (x & 0x3333333333333333ull) + ((x >> 2) & 0x3333333333333333ull);
    x = (x + (x >> 4)) & 0x0f0f0f0f0f0f0f0full;
    x = (x + (x >> 8)) & 0x001f001f001f001full;
    return gather(((x + uint64_t(32 - k) * 0x0001000100010001ull) & 0x0020002000200020ull) >> 5);
}
// Lanes of 0xffff where bit L of slots is set (slots < 16).
inline uint64_t spread(uint32_t slots) {
    uint64_t lanes = 0;
    for (int L = 0; L < 4; ++L) lanes |= uint64_t(0xffffu * (slots >> L & 1u)) << (16 * L);
    return lanes;
}

}  // namespace mask_lanes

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
